#!/bin/sh
# Regenerate refs/osd/data/ from OpenSubdiv (needs libosd-dev; build.sh installs it).
# One file per (cage, scheme, boundary, crease method): limit points + normals of every
# cage vertex and a refined mesh. `tag` means: as the cage's own `t` tags say.
set -e
cd "$(dirname "$0")"
./build.sh >/dev/null
CAGES=../../scenes/cages
mkdir -p data
rm -f data/*.txt
run() { # cage scheme boundary method level
    name="$1__$2"
    [ "$3" != tag ] && name="${name}__$3"
    [ "$4" != tag ] && name="${name}__$4"
    ./osd_ref "$2" "$3" "$4" "$5" < "$CAGES/$1.obj" > "data/$name.txt"
}
for c in cube cube_crease_sharp cube_crease_semi cube_crease_chaikin cube_corner cube_dart cube_hole \
         cube_crease_high torus_quads grid_wavy grid_wavy_edge_only grid_wavy_none mixed_polygons high_valence \
         tetrahedron icosahedron fan_disk fan_disk_crease; do
    run $c catmull-clark tag tag 2
done
run cube_crease_semi catmull-clark tag chaikin 3
run cube_crease_chaikin catmull-clark tag uniform 3
run grid_wavy catmull-clark edge-only tag 2
run mixed_polygons catmull-clark tag tag 3
for c in tetrahedron icosahedron icosahedron_creases icosahedron_chaikin torus_tris grid_tris grid_tris_edge_only \
         fan_disk fan_disk_crease; do
    run $c loop tag tag 2
done
run grid_tris loop none tag 2
run icosahedron_chaikin loop tag uniform 3
run icosahedron_creases loop tag chaikin 3
run icosahedron_chaikin loop tag chaikin 4
run cube_crease_chaikin catmull-clark tag chaikin 4
for c in cube mixed_polygons grid_wavy grid_tris; do
    run $c bilinear tag tag 2
done
ls data | wc -l

# Bfr evaluation at fixed (u, v) per face (refs/osd/bfr/).
mkdir -p bfr
rm -f bfr/*.txt
bfr() { # cage scheme
    ./bfr_ref "$2" tag tag < "$CAGES/$1.obj" > "bfr/$1__$2.txt"
}
for c in cube torus_quads cube_crease_sharp cube_crease_semi cube_crease_chaikin cube_corner cube_dart cube_hole \
         grid_wavy grid_wavy_edge_only grid_wavy_none mixed_polygons high_valence fan_disk_crease tetrahedron; do
    bfr $c catmull-clark
done
# Not icosahedron_chaikin: there Bfr disagrees (1e-4) with Far's own uniform refinement at
# dyadic points (limn agrees with Far, tests/subdiv_osd.rs + tests/subdiv_eval.rs).
for c in icosahedron torus_tris icosahedron_creases grid_tris grid_tris_edge_only fan_disk_crease tetrahedron; do
    bfr $c loop
done
for c in mixed_polygons grid_tris; do
    bfr $c bilinear
done
ls bfr | wc -l
