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
# The generator runs `ruff` from PATH on its output: the pinned one in its own virtualenv.
(cd "$here" && PATH="$gen/bin:$PATH" RUFF_NO_CACHE=true "$gen/bin/openapi-python-client" generate \
  --path openapi.json --config python-config.yaml --meta pdm --output-path python --overwrite)

echo "generating the TypeScript types in clients/typescript/src/schema.d.ts"
ts=$here/typescript
[[ -d $ts/node_modules ]] || npm ci --prefix "$ts" --no-audit --no-fund
(cd "$ts" && node_modules/.bin/openapi-typescript ../openapi.json --output src/schema.d.ts)
# src/index.ts must still compile against the new types.
(cd "$ts" && node_modules/.bin/tsc -p . --noEmit)
echo "clients regenerated; commit clients/openapi.json, clients/python and clients/typescript/src"
