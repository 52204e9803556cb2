#!/usr/bin/env bash
# `make install`: Debian's PostgreSQL server binaries for the PostgreSQL store's tests and
# `affirl bench --only replicas` (they start their own server in a temporary folder with
# initdb/pg_ctl; no cluster is created or started here). Never fails the install: without the
# binaries those tests are skipped with the reason, and this says how to install them.
set -uo pipefail

if compgen -G "/usr/lib/postgresql/*/bin/initdb" >/dev/null || command -v initdb >/dev/null; then
  echo "PostgreSQL tests: initdb found ($(compgen -G '/usr/lib/postgresql/*/bin/initdb' | tail -n 1 || command -v initdb))"
  exit 0
fi
if ! command -v apt-get >/dev/null; then
  echo "PostgreSQL tests: no PostgreSQL server binaries and no apt-get; install PostgreSQL" \
       "(initdb, pg_ctl on PATH), or set AFFIRL_PG_BIN to their folder, or the tests are skipped"
  exit 0
fi
if [[ $(id -u) == 0 ]]; then
  as=()
elif command -v sudo >/dev/null && sudo -n true 2>/dev/null; then
  as=(sudo -n)
else
  echo "PostgreSQL tests: no server binaries; install them with  sudo apt-get install postgresql" \
       " (or they are skipped)"
  exit 0
fi
echo "PostgreSQL tests: installing Debian's postgresql"
if ! { "${as[@]}" apt-get update -qq &&
       "${as[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq postgresql >/dev/null; }; then
  echo "PostgreSQL tests: apt-get could not install postgresql; the tests will be skipped"
fi
exit 0
