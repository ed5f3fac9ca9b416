#!/bin/sh
# Regenerate refs/osd/data/bfr/ from OpenSubdiv's Bfr (needs libosd-dev; build.sh
# installs it). One file per (cage, scheme, boundary, crease method): limit positions
# and normals on a fixed (u, v) grid of every face (see bfr_eval.cpp for the grid and
# the sub-face convention). `tag` means: as the cage's own `t` tags say.
set -e
cd "$(dirname "$0")"
./build.sh >/dev/null
CAGES=../../scenes/cages
mkdir -p data/bfr
rm -f data/bfr/*.txt
run() { # cage scheme boundary method
    name="$1__$2"
    [ "$3" != tag ] && name="${name}__$3"
    [ "$4" != tag ] && name="${name}__$4"
    ./bfr_eval "$2" "$3" "$4" < "$CAGES/$1.obj" > "data/bfr/$name.txt"
}
for c in cube cube_crease_sharp cube_crease_semi cube_crease_chaikin cube_corner cube_dart cube_hole \
         torus_quads grid_quads grid_wavy grid_wavy_edge_only grid_wavy_none mixed_polygons high_valence \
         tetrahedron icosahedron icosahedron_creases fan_disk fan_disk_crease grid_tris; do
    run $c catmull-clark tag tag
done
run grid_wavy catmull-clark edge-only tag
run grid_wavy catmull-clark none tag
run cube_crease_semi catmull-clark tag chaikin
run cube_crease_chaikin catmull-clark tag uniform
for c in tetrahedron icosahedron icosahedron_creases icosahedron_chaikin torus_tris grid_tris grid_tris_edge_only \
         fan_disk fan_disk_crease; do
    run $c loop tag tag
done
run grid_tris loop none tag
run grid_tris loop edge-only tag
run icosahedron_chaikin loop tag uniform
run icosahedron_creases loop tag chaikin
for c in cube mixed_polygons grid_wavy grid_tris icosahedron; do
    run $c bilinear tag tag
done
ls data/bfr | wc -l
