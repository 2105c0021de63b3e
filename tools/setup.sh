#!/usr/bin/env bash
# Creates tools/.venv with the reference packages (scipy, pyfuzzylite, mcap) from PyPI, and
# installs Debian's Chromium for the report's browser test if it is missing.
# The tests read the committed fixtures and need neither; with them they also compare against
# live references and load the HTML report in a headless browser.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ ! -x "$here/.venv/bin/python" ]; then
  python3 -m venv "$here/.venv"
fi
"$here/.venv/bin/pip" install -q -r "$here/requirements.txt"
echo "reference environment ready: $here/.venv"
if [ ! -x /usr/bin/chromium ]; then
  sudo=""
  [ "$(id -u)" = 0 ] || sudo="sudo"
  echo "installing chromium from Debian (for the report test)"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq chromium >/dev/null
fi
echo "chromium: $(/usr/bin/chromium --version 2>/dev/null || echo missing)"
