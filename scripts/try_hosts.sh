#!/usr/bin/env bash
# The two host examples as a user runs them:
# - host-sdl: its own SDL window and context (headless: SDL's offscreen EGL driver), its own
#   scene and textures, glfx bloom + scattering + tone mapping through borrowed handles, into its
#   default framebuffer; a screenshot of the back buffer.
# - host-egui: eframe (glow) under Xvfb, glfx in an egui paint callback; the app captures every
#   frame and fails if egui's widgets are missing from any; a screenshot of the last frame, and an
#   `import -window root` grab of a longer run.
# Each screenshot must not be flat (ImageMagick's standard deviation). Needs: xvfb xauth imagemagick.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${OUT_DIR:-target/try-hosts}
mkdir -p "$out"
cargo build -q -p host-sdl -p host-egui

not_flat() {
    local sd
    sd=$(/usr/bin/convert "$1" -colorspace Gray -format '%[fx:standard_deviation]' info:)
    echo "$1: grey standard deviation $sd"
    awk -v s="$sd" 'BEGIN { exit !(s > 0.05) }' || { echo "FAIL: $1 is flat"; exit 1; }
}

target/debug/host-sdl --headless --frames 5 --screenshot "$out/host-sdl.png"
not_flat "$out/host-sdl.png"

display=:$((80 + RANDOM % 9))
Xvfb "$display" -screen 0 1024x768x24 -nolisten tcp >"$out/xvfb.log" 2>&1 &
xvfb=$!
trap 'kill $xvfb 2>/dev/null || true' EXIT
export DISPLAY=$display
unset WAYLAND_DISPLAY
for _ in $(seq 50); do xdpyinfo >/dev/null 2>&1 && break; sleep 0.1; done 2>/dev/null || sleep 2
timeout 120 target/debug/host-egui --frames 5 --screenshot "$out/host-egui.png"
not_flat "$out/host-egui.png"
timeout 120 target/debug/host-egui --frames 400 &
app=$!
sleep 4
/usr/bin/import -window root "$out/host-egui-root.png"
wait $app
not_flat "$out/host-egui-root.png"
echo "host examples OK"
