#!/usr/bin/env bash
# Latency of the operator ↔ robot link on loopback, two processes (release build): seed 000's
# operator (`gauntlet run --robot zenoh://…`) drives `gauntlet robot` for SECONDS (default 20).
# Prints the operator's in-process glove sample → command figure and the robot's measured legs
# (send → receipt, receipt → applied, oldest input → applied), p50 / p99 / max.
#   tools/link_latency.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
cargo build --release -q -p gauntlet
g=target/release/gauntlet
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
"$g" keys --dir "$dir/keys" >/dev/null
sed "s/time_limit_s = 300.0/time_limit_s = $seconds.0/" assets/scenarios/glove-fuzzy-ur3e.toml > "$dir/s.toml"
"$g" robot --listen "tcp/127.0.0.1:$port" --users "$dir/keys/users.txt" --duration $((seconds + 3)) \
    --status-every 0 > "$dir/robot.txt" 2>/dev/null &
sleep 1
"$g" run --config "$dir/s.toml" --robot "zenoh://127.0.0.1:$port" --credentials "$dir/keys/operator.cred" \
    --no-record > "$dir/run.txt" 2>/dev/null || true
wait
echo "operator (in process):"
grep -E "sample->command|control step|deadline misses" "$dir/run.txt" | sed 's/^/  /'
echo "robot (across the link):"
sed 's/^/  /' "$dir/robot.txt"
