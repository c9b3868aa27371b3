#!/usr/bin/env bash
# The batch workflow's overhead, measured: a synthetic greenhouse of N plants (default 20)
# reconstructed (1) one `plantrec reconstruct` after another (the baseline), (2) through
# Snakemake on this machine, (3) through Snakemake on a single-node Slurm started here (root
# only), then (4) a second Snakemake run with nothing changed, and (5) one corrupt scan among
# them. Prints a table; the ratios are against the baseline of the same run.
#   bench/batch_bench.sh [PLANTS] [PLANTREC]
set -uo pipefail
N=${1:-20}
REPO=$(cd "$(dirname "$0")/.." && pwd)
PLANTREC=$(realpath "${2:-$REPO/build/cli/plantrec}")
T=$(mktemp -d /tmp/plantrec-batch-bench-XXXXXX)
trap '[ -n "${SLURM_TEST_DIR:-}" ] && stop_slurm_cluster; rm -rf "$T"' EXIT
now() { date +%s.%N; }
since() { awk -v a="$(now)" -v b="$1" 'BEGIN { printf "%.2f", a - b }'; }

echo "== generating $N plants (12 views each, clutter scene)"
snakemake -s "$REPO/workflow/greenhouse.smk" --cores 2 --directory "$T/scans" -q --config plants="$N" plantrec="$PLANTREC" >/dev/null 2>&1 || { echo "greenhouse.smk failed"; exit 1; }
scans=$(cd "$T/scans" && ls -d plant*/day1)

echo "== 1. one plantrec reconstruct after another"
t0=$(now)
for s in $scans; do "$PLANTREC" -q --threads 2 reconstruct "$T/scans/$s" -o "$T/single/$s"; [ $? -le 3 ] || echo "  $s failed"; done
single=$(since "$t0")

batch() {  # batch PROFILE OUT: the workflow's wall time
  local t; t=$(now)
  snakemake -s "$REPO/workflow/Snakefile" --profile "$REPO/workflow/profiles/$1" --directory "$2" \
    --config scans="$T/scans" plantrec="$PLANTREC" >"$2.log" 2>&1 || echo "  the $1 batch failed (see $2.log)" >&2
  since "$t"
}
echo "== 2. Snakemake, local"
local_s=$(batch local "$T/local")
echo "== 4. Snakemake again, nothing changed"
again_s=$(batch local "$T/local")
grep -q "Nothing to be done" "$T/local.log" || echo "  the second run did something"

echo "== 3. Snakemake on a local Slurm"
slurm_s=NaN
source "$REPO/tests/workflow/slurm_cluster.sh"
if start_slurm_cluster "$T/slurm" >/dev/null; then
  export USER=${USER:-$(id -un)}
  slurm_s=$(batch slurm "$T/slurm-out")
  # Where Slurm's extra time goes: inside its jobs (their RunTime, whole seconds: Snakemake and
  # srun starting in the job, then plantrec) or between them (scheduling, status polling).
  in_jobs=$(scontrol show job -o | grep -o 'RunTime=[0-9:]*' | awk -F'[=:]' '{ s += $2 * 3600 + $3 * 60 + $4 } END { print s }')
  stop_slurm_cluster
else
  echo "  skipped: no local Slurm"
fi

echo "== 5. one corrupt scan among them"
first=$(echo "$scans" | head -1)
printf 'not a PNG' > "$T/scans/$first/depth/000003.png"
batch local "$T/corrupt" >/dev/null
complete=$(ls "$T"/corrupt/plant*/day1/complete.json 2>/dev/null | wc -l)
models=$(grep -c ',model,' "$T/corrupt/summary.csv" 2>/dev/null || echo 0)

ratio() { [ "$1" = NaN ] && echo "-" || awk -v x="$1" -v s="$single" 'BEGIN { printf "%+.1f %%", 100 * (x - s) / s }'; }
echo
echo "batch of $N plants, 12 views each ($(nproc) cores)"
printf "| %-40s | %9s | %12s |\n" "run" "wall, s" "vs singles"
printf "| %-40s | %9.1f | %12s |\n" "one plantrec reconstruct after another" "$single" "baseline"
printf "| %-40s | %9.1f | %12s |\n" "snakemake, local profile" "$local_s" "$(ratio "$local_s")"
printf "| %-40s | %9s | %12s |\n" "snakemake, local Slurm" "$( [ "$slurm_s" = NaN ] && echo - || printf %.1f "$slurm_s")" "$(ratio "$slurm_s")"
printf "| %-40s | %9.1f | %12s |\n" "snakemake again, nothing changed" "$again_s" "(target <= 5 s)"
[ "$slurm_s" != NaN ] && awk -v w="$slurm_s" -v j="$in_jobs" -v s="$single" -v n="$N" 'BEGIN {
  printf "Slurm: %.1f s more than the singles, %.2f s per job: %.1f s inside the jobs (RunTime %d s in all), %.1f s between them\n", w - s, (w - s) / n, j - s, j, w - j }'

echo "one corrupt scan among $N: $complete folders complete, $models models in summary.csv (expected $((N - 1)) and the corrupt one's row 'failed')"
grep "^$first," "$T/corrupt/summary.csv" | cut -c1-200
