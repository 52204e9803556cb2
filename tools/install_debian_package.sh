#!/usr/bin/env bash
# `make install`: a Debian package a test or benchmark needs, when none of its commands is on
# PATH (Chromium for the recognition page's browser test: Playwright drives the system's
# browser and downloads none; wrk for the throughput benchmark; PostgreSQL's server binaries,
# off PATH, for the PostgreSQL store's tests, which start their own server in a temporary
# folder: no cluster is created here). Never fails the install:
# without the package what needs it is skipped with the reason, and this says how to get it.
#   usage: install_debian_package.sh PACKAGE "WHAT NEEDS IT" COMMAND|PATH-PATTERN ...
set -uo pipefail

package=$1 needed_by=$2
shift 2
for name in "$@"; do  # a command on PATH, or a path pattern (a binary off PATH)
  if [[ $name == */* ]]; then
    if found=$(compgen -G "$name" | tail -n 1); then
      echo "$needed_by: found $found"
      exit 0
    fi
  elif command -v "$name" >/dev/null; then
    echo "$needed_by: $name found at $(command -v "$name")"
    exit 0
  fi
done

if ! command -v apt-get >/dev/null; then
  echo "$needed_by: no $package and no apt-get; install $package, or it is skipped"
  exit 0
fi
if [[ $(id -u) == 0 ]]; then
  as=()
elif command -v sudo >/dev/null && sudo -n true 2>/dev/null; then
  as=(sudo -n)
else
  echo "$needed_by: no $package; install it with  sudo apt-get install $package  (or it is skipped)"
  exit 0
fi
echo "$needed_by: installing Debian's $package"
if ! { "${as[@]}" apt-get update -qq &&
       "${as[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$package" >/dev/null; }; then
  echo "$needed_by: apt-get could not install $package; it will be skipped"
fi
exit 0
