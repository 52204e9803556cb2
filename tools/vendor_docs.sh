#!/usr/bin/env bash
# Refreshes the API docs' vendored assets (service/api/static/swagger-ui and .../redoc) from
# npm, so /docs and /redoc need no CDN. Not run by `make install`: the files are committed;
# this says where they came from and redoes it for another version.
#   SWAGGER_UI=5.36.0 REDOC=2.5.1 bash tools/vendor_docs.sh
set -euo pipefail
cd "$(dirname "$0")/.."
SWAGGER_UI=${SWAGGER_UI:-5.36.0}
REDOC=${REDOC:-2.5.1}
STATIC=service/api/static
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT

unpack() {  # unpack NAME@VERSION DIR
    (cd "$WORK" && npm pack --silent "$1" >/dev/null)
    mkdir -p "$WORK/$2" && tar xzf "$WORK"/*.tgz -C "$WORK/$2" --strip-components=1
    rm "$WORK"/*.tgz
}

unpack "swagger-ui-dist@$SWAGGER_UI" swagger
for f in swagger-ui-bundle.js swagger-ui-bundle.js.LICENSE.txt swagger-ui.css favicon-32x32.png \
         LICENSE NOTICE; do
    cp "$WORK/swagger/$f" "$STATIC/swagger-ui/$f"
done
echo "swagger-ui-dist $SWAGGER_UI (npm): swagger-ui-bundle.js, swagger-ui.css and" \
     "favicon-32x32.png, unchanged (tools/vendor_docs.sh). Swagger UI 5 renders OpenAPI 3.1;" \
     "the swagger-ui-bundle package on PyPI (4.15.5) does not" >"$STATIC/swagger-ui/VERSION"

unpack "redoc@$REDOC" redoc
cp "$WORK/redoc/bundles/redoc.standalone.js" "$WORK/redoc/bundles/redoc.standalone.js.LICENSE.txt" \
   "$WORK/redoc/LICENSE" "$STATIC/redoc/"
# ReDoc draws Redocly's logo from cdn.redoc.ly beside "API docs by Redocly", with no option
# to leave it out: offline that is a failed request on every load. The one change made.
LOGO='src:"https://cdn.redoc.ly/redoc/logo-mini.svg"'
grep -qF "$LOGO" "$STATIC/redoc/redoc.standalone.js" || { echo "the logo is no longer $LOGO" >&2; exit 1; }
sed -i "s|$LOGO|src:\"data:,\"|" "$STATIC/redoc/redoc.standalone.js"
echo "redoc $REDOC (npm), bundles/redoc.standalone.js (tools/vendor_docs.sh): ReDoc is not" \
     "on PyPI. One change: the Redocly logo's src (cdn.redoc.ly) is data:, so the page fetches" \
     "nothing from another host" >"$STATIC/redoc/VERSION"
