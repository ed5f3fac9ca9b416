#!/usr/bin/env bash
# Render the reference images of scenes/refs/ with Embree 3's tutorials and POV-Ray 3.7,
# and write refs/manifest.json (scene hashes, tool versions, exact command lines).
#
#   refs/generate.sh            all cases
#   refs/generate.sh ev_cube_sharp pt_direct_loop   only these
#
# Environment: LIMN (limn binary; default: cargo build --release and use it),
# PRERENDER_SPP (pathtracer samples per pixel; default 1024), OUT (default refs/).
# Needs root (or the packages already installed) for embree-tools and povray.
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/.." && pwd)"
OUT="${OUT:-$ROOT/refs}"
SPP="${PRERENDER_SPP:-1024}"
# Cages are refined this many levels with limn's rules before Embree sees them: Embree
# shades subdivision meshes with the flat normal of its own tessellation (REFERENCES.md).
# A scene may ask for another depth with a comment line `# prerefine: N`.
DEFAULT_PREREFINE=2

need() { # command package
    if ! command -v "$1" >/dev/null 2>&1; then
        echo "installing $2" >&2
        if [ "$(id -u)" = 0 ]; then
            apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$2"
        else
            echo "error: $1 missing; install the Debian package $2" >&2
            exit 1
        fi
    fi
}
need viewer embree-tools
need pathtracer embree-tools
need povray povray
need sha256sum coreutils
need idiff openimageio-tools

# POV-Ray stamps the render date into its PNGs: keep a committed PNG whose pixels are
# unchanged, so regenerating does not churn the repository.
copy_png() { # src dst
    if [ -f "$2" ] && idiff -q "$1" "$2" >/dev/null 2>&1; then return; fi
    cp "$1" "$2"
}

if [ -z "${LIMN:-}" ]; then
    (cd "$ROOT" && cargo build --release --quiet)
    LIMN="${CARGO_TARGET_DIR:-$ROOT/target}/release/limn"
fi

embree_version="$(dpkg-query -W -f='${Version}' embree-tools 2>/dev/null || echo unknown)"
povray_version="$(dpkg-query -W -f='${Version}' povray 2>/dev/null || echo unknown)"
limn_commit="$(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)"

mkdir -p "$OUT/embree" "$OUT/pov"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

cases=("$@")
if [ ${#cases[@]} = 0 ]; then
    for f in "$ROOT"/scenes/refs/*.toml; do cases+=("$(basename "$f" .toml)"); done
fi

hash() { sha256sum "$1" | cut -d' ' -f1; }
json_str() { printf '"%s"' "$(printf '%s' "$1" | sed 's/\\/\\\\/g; s/"/\\"/g')"; }
run() { # record and run a command line (from the current folder)
    echo "  $*" >&2
    "$@" >"$WORK/log" 2>&1 || { cat "$WORK/log" >&2; return 1; }
}

entries=()
for case in "${cases[@]}"; do
    scene="$ROOT/scenes/refs/$case.toml"
    [ -f "$scene" ] || { echo "error: no scene $scene" >&2; exit 1; }
    echo "$case" >&2
    cage="$(sed -n 's/^file = "\(.*\)"/\1/p' "$scene" | tail -1)"
    cage_hash=""
    [ -n "$cage" ] && cage_hash="$(hash "$ROOT/scenes/refs/$cage")"
    PREREFINE="$(sed -n 's/^# prerefine: *\([0-9]*\).*/\1/p' "$scene" | head -1)"
    PREREFINE="${PREREFINE:-$DEFAULT_PREREFINE}"
    # Export first: schemes limn does not have yet are skipped, not fatal.
    if ! "$LIMN" export "$scene" --to embree --prerefine "$PREREFINE" -o "$WORK/$case.xml" 2>"$WORK/err"; then
        echo "  skipped: $(cat "$WORK/err")" >&2
        continue
    fi
    # The command file is kept; the XML (large for tessellated objects) only by its hash.
    cp "$WORK/$case.cmd" "$OUT/embree/"
    cmds=()
    outputs=()
    cd "$WORK"
    case "$case" in
        ev_*)
            for shader in eyelight Ng; do
                line="$(grep "^viewer .*--shader $shader " "$case.cmd")"
                run bash -c "$line"
                cp "$case.$shader.ppm" "$OUT/embree/"
                cmds+=("$line")
                outputs+=("embree/$case.$shader.ppm")
            done
            ;;
        pt_*)
            line="$(grep '^pathtracer ' "$case.cmd" | sed "s/--spp [0-9]*/--spp $SPP/")"
            run bash -c "$line"
            cp "$case.pathtracer.ppm" "$OUT/embree/"
            cmds+=("$line")
            outputs+=("embree/$case.pathtracer.ppm")
            ;;
    esac
    cd - >/dev/null
    if [[ "$case" == pt_direct_* ]]; then
        # POV-Ray: the direct pass (lights), and the environment pass when there is one.
        "$LIMN" export "$scene" --to pov -o "$WORK/$case.pov"
        cd "$WORK"
        w="$(sed -n 's/^width = //p' "$scene")"
        h="$(sed -n 's/^height = //p' "$scene")"
        line="povray -D +I$case.pov +W$w +H$h +O$case.png +FN16 File_Gamma=1.0 +A0.0 +AM2 +R3 -J"
        run $line
        copy_png "$case.png" "$OUT/pov/$case.png"
        cmds+=("$line")
        outputs+=("pov/$case.png")
        if [ -f "$case.env.pov" ]; then
            # The uniform environment: a radiosity pass, added to the direct pass.
            # One thread: POV-Ray's radiosity is only deterministic single-threaded.
            line="povray -D +I$case.env.pov +W$w +H$h +O$case.env.png +FN16 File_Gamma=1.0 +A0.0 +AM2 +R3 -J +WT1"
            run $line
            copy_png "$case.env.png" "$OUT/pov/$case.env.png"
            cmds+=("$line")
            outputs+=("pov/$case.env.png")
        fi
        cd - >/dev/null
        pov_hash="$(cat "$WORK/$case.pov" "$WORK/$case.env.pov" 2>/dev/null | sha256sum | cut -d' ' -f1)"
    else
        pov_hash=""
    fi
    e="    $(json_str "$case"): {\n      \"scene\": $(json_str "scenes/refs/$case.toml"),\n      \"scene_sha256\": \"$(hash "$scene")\",\n      \"cage_sha256\": \"$cage_hash\",\n      \"prerefine\": $PREREFINE,\n      \"embree_xml_sha256\": \"$(hash "$WORK/$case.xml")\",\n      \"pov_sha256\": \"$pov_hash\",\n      \"commands\": ["
    sep=""
    for c in "${cmds[@]}"; do e+="$sep\n        $(json_str "$c")"; sep=","; done
    e+="\n      ],\n      \"outputs\": {"
    sep=""
    for o in "${outputs[@]}"; do e+="$sep\n        $(json_str "$o"): \"$(hash "$OUT/$o")\""; sep=","; done
    e+="\n      }\n    }"
    entries+=("$e")
done

{
    printf '{\n  "generated_by": "refs/generate.sh",\n  "limn_commit": "%s",\n' "$limn_commit"
    printf '  "tools": {\n    "embree-tools": "%s",\n    "povray": "%s"\n  },\n' "$embree_version" "$povray_version"
    printf '  "pathtracer_spp": %s,\n  "cases": {\n' "$SPP"
    sep=""
    for e in "${entries[@]}"; do printf '%s%b' "$sep" "$e"; sep=$',\n'; done
    printf '\n  }\n}\n'
} >"$WORK/manifest.json"
if [ $# = 0 ]; then
    cp "$WORK/manifest.json" "$OUT/manifest.json"
else
    echo "partial run: manifest not updated (run without arguments to rewrite it)" >&2
fi
echo "done: $OUT" >&2
