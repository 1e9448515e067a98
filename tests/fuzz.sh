#!/usr/bin/env bash
# Runs the MAT parsing / channel validation fuzz target (tests/fuzz.rs) for SECONDS seconds
# (default 600), in rounds of fresh random cases, and fails at the first panic.
set -euo pipefail
cd "$(dirname "$0")/.."
budget="${1:-600}"
per_round="${VDYN_FUZZ_CASES:-20000}"
cargo build --release --tests --quiet
start=$(date +%s)
rounds=0
while (( $(date +%s) - start < budget )); do
  VDYN_FUZZ_CASES="$per_round" cargo test --release --quiet --test fuzz >/dev/null
  rounds=$((rounds + 1))
done
echo "fuzz: $rounds rounds of 2×$per_round cases in $(( $(date +%s) - start )) s without a crash"
