#!/usr/bin/env bash
# Drives the demo as a user would: a real window under Xvfb, W held and mouse moves sent with
# xdotool, screenshots with ImageMagick's `import`. Checks that the window title shows FPS, that
# the view changed and that the camera moved. Needs: xvfb xauth xdotool imagemagick.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${OUT_DIR:-target/try-demo}
mkdir -p "$out"
cargo build -q -p glfx
bin=target/debug/glfx
display=:$((90 + RANDOM % 9))
Xvfb "$display" -screen 0 1280x720x24 -nolisten tcp >"$out/xvfb.log" 2>&1 &
xvfb=$!
trap 'kill $xvfb 2>/dev/null || true; [ -n "${demo:-}" ] && kill $demo 2>/dev/null || true' EXIT
export DISPLAY=$display
for _ in $(seq 50); do xdpyinfo >/dev/null 2>&1 && break; sleep 0.1; done 2>/dev/null || sleep 2

"$bin" -w 640 -h 360 --scene spheres --camera 0,4,9,0,-24 >"$out/demo.log" 2>&1 &
demo=$!
win=$(timeout 30 xdotool search --sync --name '^glfx' | head -n1) || { cat "$out/demo.log"; echo "FAIL: no demo window"; exit 1; }
sleep 3
title=$(xdotool getwindowname "$win")
echo "window title: $title"
[[ $title == *FPS* && $title == *GPU* ]] || { echo "FAIL: the title shows no FPS/GPU times"; exit 1; }
xdotool windowactivate --sync "$win" 2>/dev/null || xdotool windowfocus "$win"
/usr/bin/import -window root "$out/before.png"
xdotool keydown w; sleep 1.5; xdotool keyup w
xdotool key g
for _ in $(seq 10); do xdotool mousemove_relative -- 12 0; sleep 0.05; done
xdotool key g
sleep 1
/usr/bin/import -window root "$out/after.png"
xdotool key Escape
timeout 20 tail --pid=$demo -f /dev/null || true
cat "$out/demo.log"
changed=$(/usr/bin/compare -metric AE "$out/before.png" "$out/after.png" null: 2>&1 || true)
echo "pixels changed: $changed"
[ "${changed%%.*}" -gt 2000 ] || { echo "FAIL: the view did not change"; exit 1; }
pose=$(grep '^camera:' "$out/demo.log" | tail -n1 | cut -d' ' -f2)
echo "final camera: $pose (start 0,4,9,0,-24)"
IFS=, read -r x y z yaw pitch <<<"$pose"
moved=$(python3 -c "import math;print(math.dist((float('$x'),float('$y'),float('$z')),(0,4,9)) > 1.0)")
[ "$moved" = True ] || { echo "FAIL: W did not move the camera"; exit 1; }
turned=$(python3 -c "print(abs(float('$yaw')) > 1.0)")
[ "$turned" = True ] || { echo "FAIL: mouse look did not turn the camera (yaw $yaw)"; exit 1; }
echo "try_demo: OK"
