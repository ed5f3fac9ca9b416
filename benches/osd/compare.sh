#!/bin/sh
# limn vs OpenSubdiv on the same machine, same run, same cage:
#   * uniform refinement to level 4 + limit points: benches/subdiv.rs vs far_bench.cpp
#     (limn on all threads and on 1 thread; Far is serial)
#   * tessellation at uniform rate 2^LEVEL: benches/tess.rs vs bfr_bench.cpp
#     (1 thread each, then all threads)
# Usage: benches/osd/compare.sh [TESS_LEVEL]   (default 2, i.e. rate 4)
# Installs libosd-dev (Debian) if its headers are missing.
set -eu
cd "$(dirname "$0")/../.."
LEVEL=${1:-2}
RATE=$((1 << LEVEL))
THREADS=$(nproc)
OUT=${TMPDIR:-/tmp}/limn-osd-bench
mkdir -p "$OUT"

if [ ! -f /usr/include/opensubdiv/bfr/surface.h ]; then
    apt-get install -y libosd-dev
fi
CXX=${CXX:-g++}
$CXX -O2 -std=c++17 benches/osd/far_bench.cpp -o "$OUT/far_bench" -losdCPU
$CXX -O2 -std=c++17 benches/osd/bfr_bench.cpp -o "$OUT/bfr_bench" -losdCPU -lpthread

cargo build --release --benches --quiet
run_bench() { # name args...
    name=$1; shift
    cargo bench --quiet --bench "$name" -- "$@"
}
echo "load: $(cut -d' ' -f1-3 /proc/loadavg) on $THREADS cores"
run_bench subdiv --cage-out "$OUT/cage.obj" | tee "$OUT/limn_subdiv.txt"
"$OUT/far_bench" "$OUT/cage.obj" | tee "$OUT/osd_far.txt"
RAYON_NUM_THREADS=1 run_bench subdiv | tee "$OUT/limn_subdiv_1.txt"
RAYON_NUM_THREADS=1 run_bench tess --level "$LEVEL" | tee "$OUT/limn_tess_1.txt"
"$OUT/bfr_bench" "$OUT/cage.obj" "$RATE" 1 | tee "$OUT/osd_bfr_1.txt"
run_bench tess --level "$LEVEL" | tee "$OUT/limn_tess_n.txt"
"$OUT/bfr_bench" "$OUT/cage.obj" "$RATE" "$THREADS" | tee "$OUT/osd_bfr_n.txt"

result() { grep "^RESULT $2 " "$OUT/$1" | cut -d' ' -f3; }
echo
echo "== summary (ratio > 1: limn faster) =="
awk -v l="$(result limn_subdiv.txt limn_refine_limit_ms)" -v o="$(result osd_far.txt osd_refine_limit_ms)" \
    'BEGIN { printf "refine L4 + limit:  limn %.0f ms (%s threads), OpenSubdiv Far %.0f ms (1 thread), ratio %.2f\n", l, "'"$THREADS"'", o, o / l }'
awk -v l="$(result limn_subdiv_1.txt limn_refine_limit_ms)" -v o="$(result osd_far.txt osd_refine_limit_ms)" \
    'BEGIN { printf "refine L4 + limit:  limn %.0f ms (1 thread), OpenSubdiv Far %.0f ms (1 thread), ratio %.2f\n", l, o, o / l }'
for n in 1 n; do
    awk -v l="$(result limn_tess_$n.txt limn_tess_tris_per_s)" -v o="$(result osd_bfr_$n.txt osd_tess_tris_per_s)" -v t="$n" \
        'BEGIN { printf "tessellation rate '"$RATE"' (%s threads): limn %.3g tri/s, OpenSubdiv Bfr %.3g tri/s, ratio %.2f\n", t, l, o, l / o }'
    awk -v u="$(result limn_tess_$n.txt limn_tess_reused_tris_per_s)" -v o="$(result osd_bfr_$n.txt osd_tess_tris_per_s)" \
        'BEGIN { printf "  limn, one Tessellator into a reused mesh: %.3g tri/s, ratio %.2f\n", u, u / o }'
done
echo "limn peak heap per triangle: $(result limn_tess_n.txt limn_tess_bytes_per_tri) bytes"
