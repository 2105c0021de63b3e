#!/usr/bin/env bash
# Creates tools/.venv with the reference packages (scipy, pyfuzzylite, mcap, rosbags) and
# tools/.venv-kin with Pinocchio and TRAC-IK from PyPI, and
# installs Debian's Chromium for the report's browser test if it is missing.
# The tests read the committed fixtures and need neither; with them they also compare against
# live references and load the HTML report in a headless browser.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
if [ ! -x "$here/.venv/bin/python" ]; then
  python3 -m venv "$here/.venv"
fi
# --no-compile: no bytecode for every module of every package up front (half of the install's
# CPU time on a clean machine: 66 -> 29 s); Python compiles what the checks import when they
# import it.
"$here/.venv/bin/pip" install -q --no-compile -r "$here/requirements.txt"
echo "reference environment ready: $here/.venv"
# Pinocchio and TRAC-IK for tools/ik_vs_tracik.py: a venv of their own (they need numpy 2).
if [ ! -x "$here/.venv-kin/bin/python" ]; then
  python3 -m venv "$here/.venv-kin"
fi
"$here/.venv-kin/bin/pip" install -q --no-compile -r "$here/requirements-kin.txt"
echo "kinematics references ready: $here/.venv-kin"
if [ ! -x /usr/bin/chromium ]; then
  sudo=""
  [ "$(id -u)" = 0 ] || sudo="sudo"
  echo "installing chromium from Debian (for the report test)"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq chromium >/dev/null
fi
echo "chromium: $(/usr/bin/chromium --version 2>/dev/null || echo missing)"
