#!/usr/bin/env bash
# Regenerate every reference into a scratch folder with the real tools and compare it,
# byte for byte, with what is committed under refs/ (images, command files, and the
# exported-scene hashes of refs/manifest.json); then run the reference tests.
#
#   refs/check.sh
#
# A difference means the exporter, a scene, a cage or a tool version changed: look at the
# listed files, and if the change is intended, run refs/generate.sh and commit.
set -euo pipefail

# POV-Ray stamps the render date into its PNGs: those are compared by pixels (idiff).
if ! command -v idiff >/dev/null 2>&1; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq openimageio-tools
fi

ROOT="$(cd "$(dirname "$0")/.." && pwd)"
SCRATCH="$(mktemp -d)"
trap 'rm -rf "$SCRATCH"' EXIT

OUT="$SCRATCH" "$ROOT/refs/generate.sh"

status=0
for f in "$ROOT"/refs/embree/* "$ROOT"/refs/pov/*; do
    rel="${f#"$ROOT"/refs/}"
    if [ ! -f "$SCRATCH/$rel" ]; then
        echo "missing after regeneration: refs/$rel"
        status=1
    elif [[ "$rel" == pov/* ]]; then
        if ! idiff -q "$f" "$SCRATCH/$rel" >/dev/null 2>&1; then
            echo "pixels differ: refs/$rel"
            status=1
        fi
    elif ! cmp -s "$f" "$SCRATCH/$rel"; then
        echo "differs: refs/$rel"
        status=1
    fi
done
for f in "$SCRATCH"/embree/* "$SCRATCH"/pov/*; do
    rel="${f#"$SCRATCH"/}"
    case "$rel" in *.xml) continue ;; esac
    [ -f "$ROOT/refs/$rel" ] || { echo "new, not committed: refs/$rel"; status=1; }
done
# Exported scenes: compare the hashes recorded in the manifests (the commit line and the
# date-stamped POV-Ray PNG hashes differ by nature).
strip() { grep -v '"limn_commit"\|"pov/.*\.png"' "$1"; }
if ! diff <(strip "$ROOT/refs/manifest.json") <(strip "$SCRATCH/manifest.json") >"$SCRATCH/manifest.diff"; then
    echo "refs/manifest.json differs from a fresh run:"
    cat "$SCRATCH/manifest.diff"
    status=1
fi

(cd "$ROOT" && cargo test --release --quiet --test refs_embree --test refs_pov --test refs_export)
if [ $status = 0 ]; then
    echo "refs: regenerated references are identical to the committed ones"
fi
exit $status
