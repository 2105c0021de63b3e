#!/usr/bin/env bash
# The API docs with rustdoc's warnings denied (broken intra-doc links, bad code blocks): every
# workspace crate, without the dependencies' docs. Not part of .ci/run: on two cores it cost
# 30-50 s of CI's 20-minute budget (49 s of CPU beside the tests), which the scenario tests
# need. Run it before a change that touches doc comments.
set -euo pipefail
cd "$(dirname "$0")/.."
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet
echo "docs: no warnings"
