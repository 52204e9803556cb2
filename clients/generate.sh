#!/usr/bin/env bash
# Regenerate the API clients from the service's OpenAPI document (`make clients`):
#   clients/openapi.json                  the committed contract (a test compares the served one)
#   clients/python/                       openapi-python-client, package affordance_irl_client
#   clients/typescript/src/schema.d.ts    openapi-typescript types for the openapi-fetch client
# VENV names the project virtualenv (default .venv), GEN_VENV the generator's own one.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(dirname "$here")
venv=${VENV:-$repo/.venv}
case $venv in /*) ;; *) venv=$repo/$venv ;; esac

# Pinned so a regeneration reproduces the committed files; ruff formats the generated Python,
# so its version is part of the output too. The npm tools are pinned by package-lock.json.
OPC_VERSION=0.29.1
RUFF_VERSION=0.17.7

# openapi-python-client wants httpx<0.29, older than the service's, so it gets a virtualenv
# of its own (kept in the user's cache: building it takes a while, it changes only with the pin).
gen=${GEN_VENV:-${XDG_CACHE_HOME:-$HOME/.cache}/affordance-irl/openapi-python-client-$OPC_VERSION}
if [[ ! -x $gen/bin/openapi-python-client ]] ||
   ! "$gen/bin/python" -c "import importlib.metadata as m, sys
sys.exit(m.version('ruff') != '$RUFF_VERSION')" 2>/dev/null; then
  echo "installing openapi-python-client $OPC_VERSION into $gen"
  "$venv/bin/python" -m venv "$gen"
  "$gen/bin/pip" install --quiet "openapi-python-client==$OPC_VERSION" "ruff==$RUFF_VERSION"
fi

echo "writing clients/openapi.json and clients/demonstration-v1.schema.json"
"$venv/bin/affirl" openapi --out "$here/openapi.json"
"$venv/bin/affirl" openapi --demonstration-schema --out "$here/demonstration-v1.schema.json"

echo "generating the Python client in clients/python"
# openapi-python-client 0.29.1 types every operation with a security requirement as needing an
# AuthenticatedClient, even when `{}` among the requirements makes the key optional (the reads:
# keyed only when the server sets AFFIRL_READ_KEY). It reads a copy without the optional ones,
# so those functions take a Client or an AuthenticatedClient.
python_doc=$(mktemp --suffix=.json)
trap 'rm -f "$python_doc"' EXIT
"$venv/bin/python" - "$here/openapi.json" "$python_doc" <<'PY'
import json, sys
document = json.load(open(sys.argv[1], encoding="utf-8"))
for operations in document["paths"].values():
    for operation in operations.values():
        if {} in operation.get("security", []):
            del operation["security"]
json.dump(document, open(sys.argv[2], "w", encoding="utf-8"))
PY
# The generator runs `ruff` from PATH on its output: the pinned one in its own virtualenv.
# python-templates/ holds the templates that replace the generator's (the README).
(cd "$here" && PATH="$gen/bin:$PATH" RUFF_NO_CACHE=true "$gen/bin/openapi-python-client" generate \
  --path "$python_doc" --config python-config.yaml --meta pdm --output-path python --overwrite \
  --custom-template-path python-templates)

echo "generating the TypeScript types in clients/typescript/src/schema.d.ts"
ts=$here/typescript
[[ -d $ts/node_modules ]] || npm ci --prefix "$ts" --no-audit --no-fund
# Without --default-non-nullable false a property with a default would be required in request
# bodies too (TrainRequest.replace, a demonstration's units), though the service fills it in.
(cd "$ts" && node_modules/.bin/openapi-typescript ../openapi.json --default-non-nullable false \
  --output src/schema.d.ts)
# src/index.ts must still compile against the new types.
(cd "$ts" && node_modules/.bin/tsc -p . --noEmit)
echo "clients regenerated; commit clients/openapi.json, clients/python and clients/typescript/src"
