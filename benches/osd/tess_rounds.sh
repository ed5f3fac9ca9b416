#!/bin/sh
# The tessellation half of benches/osd/compare.sh, repeated: ROUNDS rounds (default 10)
# of limn (benches/tess.rs, best of 3 calls) and OpenSubdiv Bfr (bfr_bench, best of 3)
# alternating, on 1 thread and on all threads; each side's best round is reported. On a
# shared machine whose load comes and goes, single runs are noise; alternating rounds
# give both sides the same chances, and the per-round median ratio is printed as well.
#   benches/osd/tess_rounds.sh [TESS_LEVEL]              (default 2, i.e. rate 4)
#   BEFORE=/path/to/older/tess-bench-binary benches/osd/tess_rounds.sh 3
# BEFORE adds an older build of the limn bench to each round (a before/after in one run).
# limn's line is tess::tessellate (skeleton and mesh new per call); "one Tessellator into
# a reused mesh" is Tessellator::tessellate_into with the skeleton built once and one
# mesh whose buffers are reused from call to call (as Bfr's refiner and buffers are).
set -eu
cd "$(dirname "$0")/../.."
LEVEL=${1:-2}
RATE=$((1 << LEVEL))
ROUNDS=${ROUNDS:-10}
THREADS=$(nproc)
OUT=${TMPDIR:-/tmp}/limn-osd-bench
mkdir -p "$OUT"
CXX=${CXX:-g++}
$CXX -O2 -std=c++17 benches/osd/bfr_bench.cpp -o "$OUT/bfr_bench" -losdCPU -lpthread
cargo build --release --benches --quiet
cargo bench --quiet --bench tess -- --level 0 --reps 1 --cage-out "$OUT/cage.obj" >/dev/null
LIMN=$(cargo bench --bench tess --no-run --message-format=json 2>/dev/null |
    grep '"kind":\["bench"\]' | grep '"name":"tess"' |
    sed -n 's/.*"executable":"\([^"]*\)".*/\1/p' | tail -1)
[ -x "$LIMN" ] || { echo "no tess bench binary found" >&2; exit 1; }
echo "start $(date -u +%H:%M:%S) UTC, load $(cut -d' ' -f1-3 /proc/loadavg) on $THREADS cores"
: >"$OUT/rounds.txt"
for _ in $(seq "$ROUNDS"); do
    for n in 1 "$THREADS"; do
        if [ -n "${BEFORE:-}" ]; then
            echo "before $n $(RAYON_NUM_THREADS=$n "$BEFORE" --level "$LEVEL" --reps 3 |
                sed -n 's/^RESULT limn_tess_tris_per_s //p')" >>"$OUT/rounds.txt"
        fi
        r=$(RAYON_NUM_THREADS=$n "$LIMN" --level "$LEVEL" --reps 3)
        echo "limn $n $(echo "$r" | sed -n 's/^RESULT limn_tess_tris_per_s //p')" >>"$OUT/rounds.txt"
        echo "reused $n $(echo "$r" | sed -n 's/^RESULT limn_tess_reused_tris_per_s //p')" >>"$OUT/rounds.txt"
        echo "bfr $n $("$OUT/bfr_bench" "$OUT/cage.obj" "$RATE" "$n" |
            sed -n 's/^RESULT osd_tess_tris_per_s //p')" >>"$OUT/rounds.txt"
    done
done
echo "end $(date -u +%H:%M:%S) UTC, load $(cut -d' ' -f1-3 /proc/loadavg)"
# Per-round ratios (each side's i-th result at a thread count belongs to round i) and
# their median: on a noisy host the median round says more than each side's best.
median() {
    awk -v w="$1" -v n="$2" '$2 == n && $1 == w { a[++i] = $3 } $2 == n && $1 == "bfr" { b[++j] = $3 }
        END {
            for (k = 1; k <= i && k <= j; k++) r[k] = a[k] / b[k]
            m = (i < j) ? i : j
            for (x = 1; x <= m; x++) for (y = x + 1; y <= m; y++) if (r[y] < r[x]) { t = r[x]; r[x] = r[y]; r[y] = t }
            if (m == 0) print 0; else if (m % 2) print r[(m + 1) / 2]; else print (r[m / 2] + r[m / 2 + 1]) / 2
        }' "$OUT/rounds.txt"
}
best() { awk -v w="$1" -v n="$2" '$1 == w && $2 == n && $3 > b { b = $3 } END { print b + 0 }' "$OUT/rounds.txt"; }
for n in 1 "$THREADS"; do
    l=$(best limn "$n")
    o=$(best bfr "$n")
    awk -v l="$l" -v o="$o" -v n="$n" -v r="$RATE" 'BEGIN {
        printf "tessellation rate %d (%d threads): limn %.3g tri/s, OpenSubdiv Bfr %.3g tri/s, ratio %.2f\n", r, n, l, o, l / o }'
    echo "  per-round median ratio: one-shot $(median limn "$n"), reused $(median reused "$n")${BEFORE:+, before $(median before "$n")} ($ROUNDS rounds)"
    u=$(best reused "$n")
    awk -v u="$u" -v o="$o" 'BEGIN {
        printf "  one Tessellator into a reused mesh: %.3g tri/s, ratio %.2f\n", u, u / o }'
    if [ -n "${BEFORE:-}" ]; then
        b=$(best before "$n")
        awk -v b="$b" -v l="$l" -v o="$o" 'BEGIN {
            printf "  before: %.3g tri/s, ratio %.2f; now / before %.2f\n", b, b / o, l / b }'
    fi
done
