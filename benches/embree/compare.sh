#!/usr/bin/env bash
# limn's BVH against Embree 3 on the same 1M-triangle scene and the same rays.
# Builds benches/embree/trace.c (installing libembree-dev with apt-get if it is missing),
# then alternates `cargo bench --bench trace` and the Embree driver ROUNDS times (default 3)
# and reports the best throughput of each and their ratio. Usage:
#   benches/embree/compare.sh            # Embree at RTC_BUILD_QUALITY_MEDIUM
#   QUALITY=high ROUNDS=5 benches/embree/compare.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
ROUNDS=${ROUNDS:-3}
QUALITY=${QUALITY:-medium}

if [ ! -f /usr/include/embree3/rtcore.h ]; then
  echo "libembree-dev missing: installing it" >&2
  if [ "$(id -u)" = 0 ]; then apt-get update && apt-get install -y libembree-dev
  else sudo apt-get update && sudo apt-get install -y libembree-dev; fi
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cc -O3 -ffp-contract=off -std=c11 -Wall -o "$work/embree_trace" benches/embree/trace.c \
  -lembree3 -lpthread -lm

cargo bench --bench trace --no-run
for round in $(seq 1 "$ROUNDS"); do
  echo "--- round $round"
  cargo bench --quiet --bench trace -- --mesh-out "$work/scene.bin" | tee -a "$work/limn.txt"
  "$work/embree_trace" "$work/scene.bin" "$QUALITY" | tee -a "$work/embree.txt"
  "$work/embree_trace" "$work/scene.bin" "$QUALITY" robust | tee -a "$work/embree.txt"
done

best() { grep "^$1 " "$2" | awk '{ if ($(NF-1) > m) m = $(NF-1) } END { print m }'; }
build() { grep "^$1 " "$2" | awk '{ v = $3; if (m == "" || v < m) m = v } END { print m }'; }
limn=$(best limn "$work/limn.txt")
embree=$(best embree "$work/embree.txt")
robust=$(best embree-r "$work/embree.txt")
echo
echo "best of $ROUNDS rounds (Mrays/s; build ms is the fastest build seen)"
printf "  limn                     %6.2f Mrays/s  build %7.1f ms\n" "$limn" "$(build limn "$work/limn.txt")"
printf "  embree (%s)          %6.2f Mrays/s  build %7.1f ms\n" "$QUALITY" "$embree" "$(build embree "$work/embree.txt")"
printf "  embree (%s, robust)  %6.2f Mrays/s  build %7.1f ms\n" "$QUALITY" "$robust" "$(build embree-r "$work/embree.txt")"
awk -v a="$limn" -v b="$embree" -v c="$robust" \
  'BEGIN { printf "  ratio limn/embree = %.2f   limn/embree-robust = %.2f\n", a / b, a / c }'
