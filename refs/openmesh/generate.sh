#!/bin/sh
# Regenerate refs/openmesh/data/ (modified butterfly, t = 1/8, levels 1 and 2) for the
# triangle cages, closed and open. OpenMesh treats every boundary as one closed 4-point
# curve, which is limn's edge-only boundary mode (tests use it for the open cages).
set -e
cd "$(dirname "$0")"
./build.sh >/dev/null
CAGES=../../scenes/cages
mkdir -p data
rm -f data/*.txt
for c in tetrahedron icosahedron torus_tris grid_tris fan_disk icosahedron_open; do
    ./butterfly_ref < "$CAGES/$c.obj" > "data/$c.txt"
done
ls data | wc -l
