#!/usr/bin/env bash
# Creates tools/.venv with the reference packages (scipy, pyfuzzylite, mcap) from PyPI.
# Only needed to regenerate fixtures or run the side-by-side benchmarks; the tests read the
# committed fixtures and need no Python.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ ! -x "$here/.venv/bin/python" ]; then
  python3 -m venv "$here/.venv"
fi
"$here/.venv/bin/pip" install -q -r "$here/requirements.txt"
echo "reference environment ready: $here/.venv"
