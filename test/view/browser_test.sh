#!/usr/bin/env bash
# The page in a real browser: headless Chromium against p3view replaying a synthetic run
# (p3dx_fake_run). Passes when the page loads without a script error, received frames, shows
# the daemon's mode and the robot's pose, and the server answered no request with an error.
# MODE live: the same run published on real udpm inside a private network namespace
# (unshare -n) and p3view listening live. Keeps a screenshot (p3view_MODE.png) and the DOM beside
# the test binaries. Exit 77 (skipped) without chromium or namespaces.
# Usage: browser_test.sh P3VIEW FAKE_RUN OUTDIR replay|live
set -euo pipefail
p3view=$1 fake_run=$2 out=$3 mode=${4:-replay}
if [ "$mode" = live ] && [ -z "${P3VIEW_IN_NETNS:-}" ]; then
  unshare -n true 2>/dev/null || { echo "SKIP: unshare -n is not permitted here"; exit 77; }
  exec unshare -n env P3VIEW_IN_NETNS=1 bash "$0" "$@"
fi
if [ -n "${P3VIEW_IN_NETNS:-}" ]; then  # the namespace's loopback carries the multicast group
  ip link set lo up
  ip link set lo multicast on
  ip route add 224.0.0.0/4 dev lo
fi
chromium=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$chromium" ]; then
  echo "SKIP: chromium is not installed (scripts/setup installs it)"
  exit 77
fi
mkdir -p "$out"
work=$(mktemp -d)
server='' publisher=''
trap 'kill $server $publisher 2>/dev/null || true; rm -rf "$work"' EXIT
if [ "$mode" = live ]; then
  "$fake_run" --url 'udpm://239.255.76.67:7667?ttl=0' --realtime --cycles 6000 --rate 50 &
  publisher=$!
  source_args=()
else
  "$fake_run" --record "$work/run.lcmlog" --cycles 3000 --rate 50
  source_args=(--log "$work/run.lcmlog")
fi
"$p3view" "${source_args[@]}" --listen 127.0.0.1:0 --duration 120 \
  >"$work/p3view.out" 2>"$work/p3view.err" &
server=$!
for _ in $(seq 100); do
  url=$(grep -o 'http://127.0.0.1:[0-9]*/' "$work/p3view.out" || true)
  [ -n "$url" ] && break
  sleep 0.1
done
[ -n "$url" ] || { echo "FAIL: p3view printed no URL"; cat "$work/p3view.err"; exit 1; }

budget=3000
browse() {  # browse FLAG...: chromium on the page with $budget ms of virtual time
  timeout 90 "$chromium" --headless --no-sandbox --disable-gpu --no-first-run \
    --user-data-dir="$work/profile" --window-size=900,700 --virtual-time-budget=$budget "$@" "$url"
}
# Virtual time runs while the page waits on nothing it knows of, so on a loaded machine the
# budget can end before the WebSocket's first frames (live, the status comes once a second of
# real time): then the page is loaded again with a longer budget, until it shows both the pose
# and the mode (5 tries, 3 s to 30 s; the live publisher runs for 120 s).
for budget in 3000 6000 10000 20000 30000; do
  browse --dump-dom >"$out/p3view_${mode}_dom.html" 2>"$work/chromium.err"
  grep -Eq 'id="pose">-?[0-9]' "$out/p3view_${mode}_dom.html" &&
    grep -Eq 'id="mode" class="mode-[a-z]' "$out/p3view_${mode}_dom.html" && break
done
browse --screenshot="$out/p3view_$mode.png" >/dev/null 2>>"$work/chromium.err"

dom="$out/p3view_${mode}_dom.html"
fail=0
check() {  # check DESCRIPTION REGEX
  if grep -Eq "$2" "$dom"; then echo "ok: $1"; else echo "FAIL: $1 (no /$2/)"; fail=1; fi
}
check "no script error" '<body[^>]* data-errors="0"'
check "frames received" 'data-frames="[1-9][0-9]*"'
check "the daemon's mode" 'id="mode" class="mode-tracking">tracking<'
check "the robot's pose" 'id="pose">-?[0-9]+\.[0-9]+, -?[0-9]+\.[0-9]+ m'
if [ "$mode" = live ]; then
  check "view-only said" 'id="access">view-only<'
else
  check "replay controls" 'id="replay"( |>)'
fi
[ -s "$out/p3view_$mode.png" ] && echo "ok: screenshot $out/p3view_$mode.png" || { echo "FAIL: no screenshot"; fail=1; }
kill -TERM "$server"
wait "$server" || true
grep -q " 0 bad requests" "$work/p3view.err" && echo "ok: no bad request" ||
  { echo "FAIL: p3view: $(cat "$work/p3view.err")"; fail=1; }
exit $fail
