#!/usr/bin/env bash
# The batch workflow end to end, through a real engine: a synthetic greenhouse (2 plants and a
# corrupt scan) through workflow/Snakefile, locally or on a single-node Slurm started here.
#   tests/workflow/batch_test.sh local|slurm PLANTREC
# Checks: the good scans' folders complete (report.html, complete.json), the corrupt one fails
# its own job only and its row in summary.csv says why, a re-run without it redoes nothing but
# the summary, a third run does nothing. Exit 77 (ctest: skipped) where the machine cannot.
set -uo pipefail
MODE=$1
PLANTREC=$(realpath "$2")
REPO=$(cd "$(dirname "$0")/../.." && pwd)
command -v snakemake >/dev/null || { echo "SKIP: snakemake is not installed (Debian: snakemake)"; exit 77; }
T=$(mktemp -d /tmp/plantrec-batch-XXXXXX)
cleanup() { [ "$MODE" = slurm ] && stop_slurm_cluster; [ -n "${KEEP:-}" ] || rm -rf "$T"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }

if [ "$MODE" = slurm ]; then
  source "$REPO/tests/workflow/slurm_cluster.sh"
  start_slurm_cluster "$T/slurm"; rc=$?
  [ $rc -eq 1 ] && exit 77
  [ $rc -ne 0 ] && exit 1
  trap cleanup EXIT  # start_slurm_cluster set its own
  export USER=${USER:-$(id -un)}  # Snakemake's Slurm executor asks sacct for $USER's account
  PROFILE=$REPO/workflow/profiles/slurm
else
  PROFILE=$REPO/workflow/profiles/local
fi

echo "== a synthetic greenhouse of 2 plants, and a corrupt scan"
snakemake -s "$REPO/workflow/greenhouse.smk" --cores 2 --directory "$T/scans" -q \
  --config plants=2 views=8 plantrec="$PLANTREC" >"$T/greenhouse.log" 2>&1 || { cat "$T/greenhouse.log"; fail "greenhouse.smk"; }
mkdir -p "$T/scans/plant99_broken"
cp -r "$T/scans/plant01_pepper/day1" "$T/scans/plant99_broken/day1"
first_depth=$(ls "$T/scans/plant99_broken/day1/depth" | head -1)
printf 'not a PNG' > "$T/scans/plant99_broken/day1/depth/$first_depth"

run() {  # run LOG: the batch workflow on the scans; its exit status
  snakemake -s "$REPO/workflow/Snakefile" --profile "$PROFILE" --directory "$T/out" \
    --config scans="$T/scans" plantrec="$PLANTREC" >"$1" 2>&1
}

echo "== the batch ($MODE), with the corrupt scan"
run "$T/run1.log" && fail "the batch succeeded although a scan is corrupt"
for s in plant01_pepper/day1 plant02_sorghum/day1; do
  grep -q '"status": "model"' "$T/out/$s/complete.json" 2>/dev/null || { tail -30 "$T/run1.log"; cat "$T/out/logs/$s.log"; fail "$s has no model"; }
  [ -s "$T/out/$s/report.html" ] || fail "$s has no report.html"
done
[ -e "$T/out/plant99_broken/day1/complete.json" ] && fail "the corrupt scan has a completion marker"
grep -q "plantrec: error: .*$first_depth" "$T/out/logs/plant99_broken/day1.log" || fail "the corrupt scan's log does not name the bad frame"
[ "$(tail -n +2 "$T/out/summary.csv" | wc -l)" -eq 3 ] || { cat "$T/out/summary.csv"; fail "summary.csv should have 3 rows"; }
grep -q "^plant99_broken/day1,failed,.*$first_depth" "$T/out/summary.csv" || { cat "$T/out/summary.csv"; fail "the failed row does not say why"; }
[ "$(grep -c ',model,' "$T/out/summary.csv")" -eq 2 ] || fail "summary.csv should hold 2 models"
if [ "$MODE" = slurm ]; then
  jobs=$(scontrol show job 2>/dev/null | grep -c 'JobState=COMPLETED')
  [ "$jobs" -ge 2 ] || { scontrol show job; fail "Slurm ran $jobs completed jobs, expected at least 2"; }
  echo "   Slurm: $jobs jobs completed"
fi

echo "== again, without the corrupt scan: only the summary is redone"
rm -rf "$T/scans/plant99_broken"
stamp=$(stat -c %Y "$T/out/plant01_pepper/day1/complete.json")
run "$T/run2.log" || { tail -30 "$T/run2.log"; fail "the second run failed"; }
[ "$(stat -c %Y "$T/out/plant01_pepper/day1/complete.json")" = "$stamp" ] || fail "the second run redid a finished scan"
[ "$(tail -n +2 "$T/out/summary.csv" | wc -l)" -eq 2 ] || fail "summary.csv should have 2 rows"

echo "== a third time: nothing to do"
run "$T/run3.log" || fail "the third run failed"
grep -q "Nothing to be done" "$T/run3.log" || { cat "$T/run3.log"; fail "the third run did something"; }
echo "PASS ($MODE)"
