#!/bin/sh
# One run report checked end to end (ctest report_*_browser): the tool writes it with
# --report, headless Chromium loads it (report_browser_check.mjs, run from the npm folder of
# fixture web_node), and the screenshot is read back with OpenCV (report_png_check).
# usage: run_report_check.sh NODE_WEB_DIR WORK_DIR PNG_CHECK MIN_FRAMES -- TOOL [ARGS...]
set -eu
node_dir="$1"; work="$2"; png_check="$3"; min_frames="$4"
shift 4
[ "$1" = "--" ] && shift
rm -rf "$work"
mkdir -p "$work"
if ! "$@" --report "$work/report" > "$work/stdout.txt" 2> "$work/stderr.txt"; then
  tail -20 "$work/stderr.txt" >&2
  echo "run_report_check: the tool failed" >&2
  exit 1
fi
if [ ! -s "$work/report/report.html" ]; then
  echo "run_report_check: no $work/report/report.html" >&2
  exit 1
fi
grep "report " "$work/stderr.txt" || true
cd "$node_dir"
node report_browser_check.mjs "$work/report/report.html" "$work/report.png" "$min_frames"
"$png_check" "$work/report.png"
