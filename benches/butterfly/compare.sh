#!/usr/bin/env bash
# Adaptive butterfly tessellation, two limn binaries side by side (e.g. before/after a
# change): `limn tessellate` of four cages at the default 1-pixel dicing rate through the
# camera of scenes/refs/pt_direct_butterfly.toml, alternating the binaries, best CPU time
# (user + sys) of ROUNDS runs each. There is no external anchor for butterfly
# evaluation at arbitrary (u, v): OpenMesh and MeshLab only refine uniformly.
#
#   benches/butterfly/compare.sh OLD_LIMN NEW_LIMN
set -euo pipefail
old=$1
new=$2
rounds=${ROUNDS:-3}
here=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
best() { # binary scene -> best CPU seconds
  local b=$1 scene=$2 t best=999999
  for _ in $(seq "$rounds"); do
    /usr/bin/time -o "$tmp/time" -f "%U %S" "$b" tessellate "$scene" -o "$tmp/out.ply" >/dev/null 2>&1
    t=$(awk '{print $1 + $2}' "$tmp/time")
    best=$(echo "$t $best" | awk '{print ($1 < $2) ? $1 : $2}')
  done
  echo "$best"
}
printf '| cage | vertices | old CPU s | new CPU s | speed-up |\n|---|---|---|---|---|\n'
for cage in icosahedron icosahedron_creases grid_tris torus_tris; do
  scene="$tmp/$cage.toml"
  cat >"$scene" <<TOML
[camera]
position = [3.4, 3.0, 4.6]
look_at = [0, -0.3, 0]
fov = 38
[film]
width = 96
height = 96
[[objects]]
type = "subdiv"
name = "b"
scheme = "butterfly"
file = "$here/scenes/cages/$cage.obj"
TOML
  vertices=$("$new" tessellate "$scene" -o "$tmp/out.ply" 2>&1 | grep -oE '[0-9]+ vertices' | head -1 | cut -d' ' -f1)
  a=$(best "$old" "$scene")
  b=$(best "$new" "$scene")
  echo "| $cage | $vertices | $a | $b | $(echo "$a $b" | awk '{printf "%.1f×", $1 / $2}') |"
done
