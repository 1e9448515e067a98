#!/bin/sh
# Time and peak memory of `vdyn inspect` on a large handling file: N samples (default 5
# million) of the seven steady-state channels, written by GNU Octave as -v7 (compressed
# Level 5) and -hdf5, inspected in full and with --headers-only. Needs octave-cli and GNU
# time (/usr/bin/time); run from the repository's root after `cargo build --release` (or
# set VDYN to another vdyn binary):
#
#     sh crates/vdyn-mat/benches/inspect_large.sh [N]
#
# Prints one row per format and mode: wall time [s] and peak resident memory [MB], and the
# channels' bytes (7 × 8 × N) the peak is compared with.
set -eu
N=${1:-5000000}
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
octave-cli --no-gui -q --eval "
  n = $N; t = (0:n-1)' * 0.01; run = mod(floor(t / 20), 15);
  vx = 12 + 0.01 * sin(t); r = 0.3 * sin(0.05 * t) + 0.001 * cos(7 * t);
  ay = vx .* r; delta_s = 17 * 2.5 * r ./ vx; beta = 0.01 * sin(0.05 * t);
  save('-v7', '$DIR/big_v7.mat', 't', 'vx', 'ay', 'r', 'delta_s', 'beta', 'run');
  save('-hdf5', '$DIR/big.h5', 't', 'vx', 'ay', 'r', 'delta_s', 'beta', 'run');" 2>/dev/null
BIN=${VDYN:-target/release/vdyn}
echo "channels: $((7 * 8 * N / 1000000)) MB ($N samples x 7 doubles)"
printf '%-8s %-14s %10s %9s %12s\n' format mode file_MB time_s peak_MB
for f in big_v7.mat big.h5; do
  size=$(($(stat -c %s "$DIR/$f") / 1000000))
  for mode in full --headers-only; do
    if [ "$mode" = full ]; then args=""; else args="--headers-only"; fi
    /usr/bin/time -f '%e %M' -o "$DIR/time" "$BIN" inspect $args "$DIR/$f" >/dev/null 2>&1 || true
    read -r secs kb < "$DIR/time"
    printf '%-8s %-14s %10s %9s %12s\n' "$f" "$mode" "$size" "$secs" "$((kb / 1000))"
  done
done
