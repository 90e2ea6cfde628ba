#!/usr/bin/env bash
# The main job: install what is missing, build (Release), print the algebra demonstration,
# compute the example diagrams (GeoJSON + SVG + PNG into out/), check each by sampling, and run
# the quick reproduction of the paper (scripts/reproduce.sh --quick). Usage: bash scripts/main-job.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/install-deps.sh
cmake --workflow --preset default
bin=build/release/src/algvor
"$bin" demo
mkdir -p out
for scene in examples/*.json; do
    name=$(basename "$scene" .json)
    "$bin" diagram "$scene" -o "out/$name.geojson" --svg "out/$name.svg"
    "$bin" verify "$scene" "out/$name.geojson" --samples 20000
    if command -v rsvg-convert >/dev/null; then rsvg-convert -w 800 "out/$name.svg" -o "out/$name.png"; fi
done
"$bin" diagram examples/anisotropic.json -o out/anisotropic-boxes.geojson --svg out/anisotropic-boxes.svg --svg-boxes --quiet
# The quick reproduction of the paper (Table 1, Figures 1 and 5, scaling, CGAL) into
# out/reproduce-quick/ (REPRODUCTION.md there); the full one is `bash scripts/reproduce.sh`.
bash scripts/reproduce.sh --quick
echo "main job: outputs in out/"
