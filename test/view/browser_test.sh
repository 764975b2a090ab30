#!/usr/bin/env bash
# The page in a real browser: headless Chromium against p3view replaying a synthetic run
# (p3dx_fake_run). Passes when the page loads without a script error, received frames, shows
# the daemon's mode and the robot's pose, and the server answered no request with an error.
# Keeps a screenshot (p3view.png) and the DOM beside the test binaries. Exit 77 (skipped)
# without chromium. Usage: browser_test.sh P3VIEW FAKE_RUN OUTDIR
set -euo pipefail
p3view=$1 fake_run=$2 out=$3
chromium=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$chromium" ]; then
  echo "SKIP: chromium is not installed (scripts/setup installs it)"
  exit 77
fi
mkdir -p "$out"
work=$(mktemp -d)
trap 'kill "$server" 2>/dev/null || true; rm -rf "$work"' EXIT
"$fake_run" --record "$work/run.lcmlog" --cycles 3000 --rate 50
"$p3view" --log "$work/run.lcmlog" --listen 127.0.0.1:0 --duration 120 \
  >"$work/p3view.out" 2>"$work/p3view.err" &
server=$!
for _ in $(seq 100); do
  url=$(grep -o 'http://127.0.0.1:[0-9]*/' "$work/p3view.out" || true)
  [ -n "$url" ] && break
  sleep 0.1
done
[ -n "$url" ] || { echo "FAIL: p3view printed no URL"; cat "$work/p3view.err"; exit 1; }

browse() {  # browse FLAG...: chromium on the page with a 3 s budget of virtual time
  timeout 90 "$chromium" --headless --no-sandbox --disable-gpu --no-first-run \
    --user-data-dir="$work/profile" --window-size=900,700 --virtual-time-budget=3000 "$@" "$url"
}
browse --dump-dom >"$out/p3view_dom.html" 2>"$work/chromium.err"
browse --screenshot="$out/p3view.png" >/dev/null 2>>"$work/chromium.err"

dom="$out/p3view_dom.html"
fail=0
check() {  # check DESCRIPTION REGEX
  if grep -Eq "$2" "$dom"; then echo "ok: $1"; else echo "FAIL: $1 (no /$2/)"; fail=1; fi
}
check "no script error" '<body[^>]* data-errors="0"'
check "frames received" 'data-frames="[1-9][0-9]*"'
check "the daemon's mode" 'id="mode" class="mode-tracking">tracking<'
check "the robot's pose" 'id="pose">-?[0-9]+\.[0-9]+, -?[0-9]+\.[0-9]+ m'
check "replay controls" 'id="replay"( |>)'
[ -s "$out/p3view.png" ] && echo "ok: screenshot $out/p3view.png" || { echo "FAIL: no screenshot"; fail=1; }
kill -TERM "$server"
wait "$server" || true
grep -q " 0 bad requests" "$work/p3view.err" && echo "ok: no bad request" ||
  { echo "FAIL: p3view: $(cat "$work/p3view.err")"; fail=1; }
exit $fail
