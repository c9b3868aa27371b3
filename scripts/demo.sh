#!/usr/bin/env bash
# The main job: sets everything up, then runs plantrec end to end on a simulated plant.
#   1. a procedural sugarcane (mesh + true traits)
#   2. a simulated Kinect v2 scan of it: two orbit rings of 12 views, with ground truth
#   3. what the scan folder holds, and one preprocessed view as a coloured PLY
#   4. a pairwise registration of two neighbouring views, checked against the ground truth
#   5. the whole reconstruction (pose graph, fused model, report.html) with its evaluation
#   6. a small greenhouse (3 simulated plants) through the batch workflow (Snakemake): summary.html
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
BIN=${BUILD_DIR:-build}/cli/plantrec
OUT=${DEMO_DIR:-demo}
rm -rf "$OUT"
mkdir -p "$OUT"
start=$(date +%s)
echo "== 1. plant"
"$BIN" plant --species sugarcane --seed 7 -o "$OUT/sugarcane.glb"
echo "== 2. simulated scan (2 rings x 12 views)"
"$BIN" simulate --plant "$OUT/sugarcane.glb" --views 12 --rings 0.6,1.2 --radius 1.4 --seed 7 -o "$OUT/scan"
cp "$OUT/sugarcane.traits.json" "$OUT/scan/groundtruth/traits.json"
echo "== 3. scan info and one view"
"$BIN" info "$OUT/scan"
"$BIN" cloud "$OUT/scan" --frame 0 --max-depth 2.5 --remove-plane -o "$OUT/view0.ply"
echo "== 4. registration of views 1 -> 0"
"$BIN" register "$OUT/scan" --pair 1 0 -o "$OUT/pair_1_0"
if "$BIN" reconstruct --help >/dev/null 2>&1; then
  echo "== 5. reconstruction"
  "$BIN" reconstruct "$OUT/scan" -o "$OUT/model"
fi
echo "== 6. a batch of 3 simulated plants through Snakemake"
snakemake -s workflow/greenhouse.smk --cores 2 --directory "$OUT/greenhouse" -q --config plants=3 views=8 plantrec="$BIN" >"$OUT/greenhouse.log" 2>&1 || { tail -20 "$OUT/greenhouse.log"; exit 1; }
snakemake -s workflow/Snakefile --profile workflow/profiles/local --directory "$OUT/batch" -q \
  --config scans="$OUT/greenhouse" plantrec="$BIN" >"$OUT/batch.log" 2>&1 || { tail -20 "$OUT/batch.log"; exit 1; }
awk -F, '{ printf "   %-22s %-9s %-6s %-8s %-9s %-10s %s\n", $1, $2, $4, $6, $9, $11, $14 }' "$OUT/batch/summary.csv"
echo "   open $OUT/model/report.html and $OUT/batch/summary.html in a browser"
echo "== done in $(( $(date +%s) - start )) s after the build; outputs in $OUT/"
