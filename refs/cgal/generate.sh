#!/bin/sh
# Regenerate refs/cgal/data/ (Doo-Sabin levels 1 and 2 from CGAL) for the closed cages.
# CGAL applies the interior corner mask at boundaries and drops boundary E/V-faces; limn
# has its own boundary rule (docs/creases-and-boundaries.md), so open cages are not here.
set -e
cd "$(dirname "$0")"
./build.sh >/dev/null
CAGES=../../scenes/cages
mkdir -p data
rm -f data/*.txt
for c in cube tetrahedron icosahedron torus_quads torus_tris mixed_polygons high_valence; do
    ./ds_ref < "$CAGES/$c.obj" > "data/$c.txt"
done
ls data | wc -l
