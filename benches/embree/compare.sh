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

# Fields of a result line: "... cpu X ms   Y Mrays/cpu-s   Z Mrays/s".
rows() { grep -E "^$1 +build .*Mrays/s" "$2"; }
best() { rows "$1" "$2" | awk '{ if ($(NF-1) > m) m = $(NF-1) } END { print m }'; }
best_cpu() { rows "$1" "$2" | awk '{ if ($(NF-3) > m) m = $(NF-3) } END { print m }'; }
build() { rows "$1" "$2" | awk '{ v = $3; if (m == "" || v < m) m = v } END { print m }'; }
summary() { # name label file
  printf "  %-26s %6.2f Mrays/s  %6.2f Mrays/cpu-s  build %7.1f ms\n" "$2" \
    "$(best "$1" "$3")" "$(best_cpu "$1" "$3")" "$(build "$1" "$3")"
}
echo
echo "best of $ROUNDS rounds (wall-clock Mrays/s, Mrays per CPU-second, fastest build)"
summary limn "limn" "$work/limn.txt"
summary embree "embree ($QUALITY)" "$work/embree.txt"
summary embree-r "embree ($QUALITY, robust)" "$work/embree.txt"
awk -v a="$(best limn "$work/limn.txt")" -v b="$(best embree "$work/embree.txt")" \
    -v c="$(best embree-r "$work/embree.txt")" \
  'BEGIN { printf "  ratio limn/embree = %.2f   limn/embree-robust = %.2f  (wall clock)\n", a / b, a / c }'
