#!/usr/bin/env bash
# BENCHMARKS.md "Doo-Sabin darts: adaptive against the uniform limit mesh they replace":
# `limn tessellate` of each surface adaptively (chain, corner, pinch) and as the uniform
# level-6 mesh (chain_u, corner_u, pinch_u), alternating, ROUNDS times (default 3).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
limn="${LIMN:-$here/../../target/release/limn}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
date -u; cat /proc/loadavg
for round in $(seq "${ROUNDS:-3}"); do
    for s in chain chain_u corner corner_u pinch pinch_u; do
        echo "$round $("$limn" tessellate "$here/$s.toml" -o "$out/$s.ply" 2>&1 | tail -1)"
    done
done
cat /proc/loadavg
