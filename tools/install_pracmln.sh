#!/usr/bin/env bash
# Install pracmln 1.2.4 into the given virtualenv.
# Its setup.py uses `distutils.command.install` without importing it, so the build process
# must have imported it already: a temporary .pth file does that (after setuptools, whose
# distutils shim would otherwise replace the module). Its declared requirements pull in
# unrelated packages, so it is installed with --no-deps; what it needs at run time is in
# pyproject.toml. The import-time fixes live in service/advisor/mln/pracmln_adapter.py.
set -euo pipefail
venv=${1:-.venv}
py="$venv/bin/python"
if "$py" -c "import importlib.metadata as m; m.version('pracmln')" >/dev/null 2>&1; then
  echo "pracmln already installed"; exit 0
fi
site=$("$py" -c "import sysconfig; print(sysconfig.get_paths()['purelib'])")
pth="$site/_affirl_prebuild_distutils.pth"
trap 'rm -f "$pth"' EXIT
echo "import setuptools, distutils.command.install" > "$pth"
"$venv/bin/pip" install --quiet --no-deps --no-build-isolation "pracmln==1.2.4"
echo "pracmln 1.2.4 installed"
