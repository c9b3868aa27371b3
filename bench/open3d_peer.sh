#!/bin/bash
# plantrec beside Open3D (bench/open3d_peer.py: Open3D's own registration, pose graph and TSDF)
# on the same simulated 24-view scans, one after the other on this machine: the wall time of each
# whole reconstruction and the errors `plantrec evaluate` gives each, as one Markdown table.
# Neither tool sees the ground truth while it reconstructs (it is moved beside the scan).
#   bench/open3d_peer.sh [PLANTREC]      (default: build/cli/plantrec; needs python3-open3d)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
plantrec=$(realpath "${1:-$here/../build/cli/plantrec}")
[ -x "$plantrec" ] || { echo "open3d_peer.sh: $plantrec is not an executable (build first)" >&2; exit 2; }
/usr/bin/python3 -c "import open3d" 2>/dev/null || { echo "open3d_peer.sh: /usr/bin/python3 has no open3d (apt-get install python3-open3d)" >&2; exit 2; }
work=$(mktemp -d "${TMPDIR:-/tmp}/plantrec-open3d-peer.XXXXXX")
trap 'rm -rf "$work"' EXIT

seconds() { local t0 t1; t0=$(date +%s.%N); "$@" > "$work/last.log" 2>&1 || { cat "$work/last.log" >&2; return 1; }; t1=$(date +%s.%N); echo "$t1 - $t0" | bc; }
# "ATE | worst view | mesh F@5mm" from plantrec evaluate's lines.
errors() {
  "$plantrec" evaluate "$1" --truth "$2" > "$work/eval.log" 2>&1 || { cat "$work/eval.log" >&2; return 1; }
  local ate worst f
  ate=$(sed -n 's/.*ATE \([0-9.]*\) mm.*/\1 mm/p' "$work/eval.log")
  worst=$(sed -n 's/.*worst view \([0-9.]* deg \/ [0-9.]* mm\).*/\1/p' "$work/eval.log")
  f=$(sed -n 's/^ *mesh .*F@5mm \([0-9.]*\).*/\1/p' "$work/eval.log")
  echo "$ate | $worst | $f"
}

echo "| scan (24 views, 2 rings) | tool | wall time | ATE | worst view | mesh F@5mm |"
echo "|---|---|---|---|---|---|"
while IFS='|' read -r name flags; do
  scan="$work/scan"; truth="$work/truth"
  rm -rf "$scan" "$truth" "$work/plantrec" "$work/open3d"
  # shellcheck disable=SC2086
  "$plantrec" simulate --species sugarcane --plant-seed 31 --views 12 --rings 0.6,1.2 $flags -o "$scan" > /dev/null 2>&1
  mv "$scan/groundtruth" "$truth"
  tp=$(seconds "$plantrec" reconstruct "$scan" -o "$work/plantrec")
  ep=$(errors "$work/plantrec" "$truth")
  to=$(seconds /usr/bin/python3 "$here/open3d_peer.py" "$scan" "$work/open3d" --ring 12)
  eo=$(errors "$work/open3d" "$truth")
  printf "| %s | plantrec | %.1f s | %s |\n" "$name" "$tp" "$ep"
  printf "| %s | Open3D 0.16 | %.1f s | %s |\n" "$name" "$to" "$eo"
  printf "| %s | time plantrec : Open3D | 1 : %.1f | | | |\n" "$name" "$(echo "$to / $tp" | bc -l)"
done <<'EOF'
sugarcane, floor|--scene floor
sugarcane, greenhouse daylight|--scene greenhouse --ambient daylight
EOF
