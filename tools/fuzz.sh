#!/usr/bin/env bash
# Run every cargo-fuzz target in turn for SECONDS each (default 600), with a memory cap on every
# allocation (-malloc_limit_mb) and on the process (-rss_limit_mb), on the committed corpora
# (new inputs that reach new code are added to them). Prints one line per target: runs, corpus
# size, and whether it found a crash (the input is then in fuzz/artifacts/TARGET/).
#   tools/fuzz.sh [SECONDS] [TARGET...]
# Needs nightly features through RUSTC_BOOTSTRAP and `cargo install cargo-fuzz`.
set -uo pipefail
cd "$(dirname "$0")/../fuzz"
seconds=${1:-600}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(recording scenario calibration urdf csv fll fis formula can devices rtde)
fi
export RUSTC_BOOTSTRAP=1
cargo fuzz build -O >/dev/null 2>&1 || { echo "cargo fuzz build failed"; exit 1; }
status=0
for t in "${targets[@]}"; do
    mkdir -p "corpus/$t" "artifacts/$t"
    log="target/fuzz-$t.log"
    cargo fuzz run -O "$t" "corpus/$t" -- -max_total_time="$seconds" -rss_limit_mb=2048 \
        -malloc_limit_mb=512 -timeout=10 -print_final_stats=1 >"$log" 2>&1
    rc=$?
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
    peak=$(grep -o 'stat::peak_rss_mb: *[0-9]*' "$log" | grep -o '[0-9]*$')
    files=$(ls "corpus/$t" | wc -l)
    if [ $rc -eq 0 ]; then
        verdict="no crash, hang or allocation over 512 MB"
    else
        verdict="FOUND A PROBLEM (exit $rc): see $log and artifacts/$t/"
        status=1
    fi
    printf '%-12s %4d s  %10s runs  peak RSS %5s MB  corpus %4d  %s\n' \
        "$t" "$seconds" "${runs:-?}" "${peak:-?}" "$files" "$verdict"
done
exit $status
