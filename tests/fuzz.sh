#!/usr/bin/env bash
# Runs the fuzz targets for SECONDS seconds (default 600): the MAT reader's
# (crates/vdyn-mat/tests/fuzz.rs) and vdyn's channel validation over the same corpus
# (tests/fuzz.rs), in rounds of fresh random cases (seed VDYN_FUZZ_SEED: the round's number
# plus the start time), and fails at the first failure, naming the round's seed. The test
# binaries are built once and copied, so that editing the sources meanwhile does not change
# what is being fuzzed.
set -euo pipefail
cd "$(dirname "$0")/.."
budget="${1:-600}"
per_round="${VDYN_FUZZ_CASES:-20000}"
# The test binary of target $2 of package $1 (not the vdyn binary cargo builds alongside).
exe() {
  cargo test --release -p "$1" --test "$2" --no-run --message-format=json 2>/dev/null \
    | grep -o "\"executable\":\"[^\"]*/deps/$2-[^\"]*\"" | tail -1 | cut -d'"' -f4
}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$(exe vdyn-mat fuzz)" "$tmp/fuzz_mat"
# vdyn's integration tests are one binary (`all`); its `fuzz::` tests are tests/fuzz.rs.
cp "$(exe vdyn all)" "$tmp/fuzz_vdyn"
start=$(date +%s)
rounds=0
while (( $(date +%s) - start < budget )); do
  seed=$((start + rounds))
  export VDYN_FUZZ_CASES="$per_round" VDYN_FUZZ_SEED="$seed"
  CARGO_MANIFEST_DIR="$PWD/crates/vdyn-mat" "$tmp/fuzz_mat" --quiet >/dev/null \
    || { echo "fuzz: the MAT reader failed with VDYN_FUZZ_SEED=$seed"; exit 1; }
  CARGO_MANIFEST_DIR="$PWD" "$tmp/fuzz_vdyn" --quiet fuzz:: >/dev/null \
    || { echo "fuzz: vdyn's validation failed with VDYN_FUZZ_SEED=$seed"; exit 1; }
  rounds=$((rounds + 1))
done
echo "fuzz: $rounds rounds of 2×2×$per_round cases ($((rounds * 4 * per_round)) inputs) in $(( $(date +%s) - start )) s without a failure"
