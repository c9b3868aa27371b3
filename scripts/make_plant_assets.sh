#!/usr/bin/env bash
# Regenerates assets/plants/: one procedural plant per species from a fixed seed, as glTF (+Y up,
# metres) with its true traits beside it. Needs the build (scripts/setup.sh).
#   scripts/make_plant_assets.sh
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BUILD_DIR:-build}/cli/plantrec
mkdir -p assets/plants
for species in sugarcane maize sorghum pepper; do
  "$BIN" plant --species "$species" --seed 1 -o "assets/plants/$species.glb"
done
