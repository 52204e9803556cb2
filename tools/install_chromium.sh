#!/usr/bin/env bash
# `make install`: Debian's Chromium for the recognition page's browser test (Playwright drives
# the system's browser; it downloads none). Never fails the install: without a browser the
# test is skipped with the reason, and this says how to install one.
set -uo pipefail

for name in chromium chromium-browser; do
  if command -v "$name" >/dev/null; then
    echo "browser test: $name found at $(command -v "$name")"
    exit 0
  fi
done

if ! command -v apt-get >/dev/null; then
  echo "browser test: no Chromium and no apt-get; install Chromium, or set AFFIRL_CHROMIUM to" \
       "its binary, or the test is skipped"
  exit 0
fi
if [[ $(id -u) == 0 ]]; then
  as=()
elif command -v sudo >/dev/null && sudo -n true 2>/dev/null; then
  as=(sudo -n)
else
  echo "browser test: no Chromium; install it with  sudo apt-get install chromium  (or it is skipped)"
  exit 0
fi
echo "browser test: installing Debian's chromium"
if ! { "${as[@]}" apt-get update -qq &&
       "${as[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; }; then
  echo "browser test: apt-get could not install chromium; the test will be skipped"
fi
exit 0
