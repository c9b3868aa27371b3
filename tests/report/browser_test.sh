#!/usr/bin/env bash
# A reconstruction's report.html and a batch summary.html, opened in headless chromium
# (check_report_in_browser.py says what is checked).   tests/report/browser_test.sh PLANTREC
set -uo pipefail
PLANTREC=$(realpath "$1")
HERE=$(cd "$(dirname "$0")" && pwd)
command -v chromium >/dev/null || { echo "SKIP: no chromium (Debian: chromium)"; exit 77; }
T=$(mktemp -d /tmp/plantrec-browser-XXXXXX)
trap 'rm -rf "$T"' EXIT
"$PLANTREC" -q simulate --species maize --plant-seed 2 --seed 2 --views 8 --rings 0.9 --radius 1.4 --scene clutter -o "$T/scan" || exit 1
"$PLANTREC" -q reconstruct "$T/scan" -o "$T/out/maize" || exit 1
"$PLANTREC" -q summary "$T/out/maize" "$T/out/missing" --csv "$T/out/summary.csv" --html "$T/out/summary.html" || exit 1
python3 "$HERE/check_report_in_browser.py" "$T/out/maize" "$T/out/summary.html"
