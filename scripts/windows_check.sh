#!/usr/bin/env bash
# The Windows check (run by CI): cross-builds the Windows binaries on Linux and runs them under
# Wine with Xvfb, on the same Mesa llvmpipe driver as the Linux tests.
#   1. installs what it needs (apt-get: mingw-w64, cmake, Wine, Xvfb, ...; rustup: the
#      x86_64-pc-windows-gnu target);
#   2. cross-builds, in one profile (release, `glfx-gl/bundled`, so SDL2 is built from source and
#      linked in), the GL test binaries and glfx.exe, and the Wine-only stub bcryptprimitives.dll
#      (scripts/wine/bcryptprimitives.c says why);
#   3. runs every glfx-tests binary under Wine (the GL tests; egl_host.rs is Linux-only and has
#      no tests on Windows), then `glfx.exe --headless --frames 5 --screenshot` and a small
#      `glfx.exe bench`;
#   4. packages both platforms (scripts/package.sh), unpacks each into a temporary folder with no
#      source tree beside it and runs the headless demo from there: Linux natively (SDL's
#      offscreen EGL driver, no display), Windows under Wine;
#   5. compares the Windows screenshots with the Linux one from the same commit.
# Wine shows that the Windows code paths (WGL context through SDL's windows driver, paths,
# asset lookup) run; it is not a Windows GPU driver. Any step that cannot run fails the check.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
start=$SECONDS
WIN_TARGET=x86_64-pc-windows-gnu
# Screenshot size: small, to keep the check short; the same for every run compared.
W=640 H=360
# Wine and Linux run the same llvmpipe, but the Windows binary's CPU side (procedural textures,
# tangents, the OBJ parser) uses mingw's maths library, not glibc's, so a few pixels may differ
# by a rounding step. Measured at 640x360 (2 cores, Mesa 22.3.6, Wine 8.0): 288 of 230,400 pixels
# (0.13%) differ, by at most 2/255 (PAE 0.0078), RMSE 1e-4; in issue 15's run, 799 (0.35%), peak
# 2/255, on the frame with `--aa none`. Allowed: at most 1% of the pixels
# differ at all, and none by more than 4/255 of full scale.
MAX_DIFF_PERMILLE=10
# The compared frames have no anti-aliasing (the default preset runs TAA): each AA method decides
# by thresholds (FXAA's edge test and search, TAA's history clip), which turn those rounding
# steps into larger local differences. Measured, Windows against Linux: FXAA 876 pixels, peak
# 11/255; TAA 9,416 pixels, peak 39/255 (five frames of history). The rendering parity this
# check is for is the frame before AA.
AA="--aa none"
MAX_PAE=0.0157
say() { printf '== windows check [%dm%02ds]: %s\n' $(((SECONDS - start) / 60)) $(((SECONDS - start) % 60)) "$*"; }
fail() {
    echo "FAIL (windows check): $*" >&2
    exit 1
}
show_log() { echo "---- $1 (last 60 lines)" >&2; tail -n 60 "$1" >&2 || true; }

# ---- 1. packages
say "system packages"
PKGS=(gcc-mingw-w64-x86-64 g++-mingw-w64-x86-64 binutils-mingw-w64-x86-64 cmake make
    wine wine64 xvfb xauth libgl1 libgl1-mesa-dri libegl-mesa0 libsdl2-dev
    libxrender1 libxrandr2 libxi6 libxcursor1 libxfixes3 libxcomposite1 libxinerama1 libxxf86vm1
    imagemagick zip unzip python3)
missing=()
for p in "${PKGS[@]}"; do
    dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    command -v apt-get >/dev/null || fail "missing packages (${missing[*]}) and no apt-get to install them"
    SUDO=""
    if [ "$(id -u)" -ne 0 ]; then
        command -v sudo >/dev/null || fail "missing packages (${missing[*]}): run as root or install sudo"
        SUDO="sudo -n"
    fi
    echo "installing: ${missing[*]}"
    $SUDO apt-get update -qq </dev/null || fail "apt-get update failed"
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
        -o Dpkg::Use-Pty=0 "${missing[@]}" </dev/null || fail "apt-get install ${missing[*]} failed"
fi

say "Rust target $WIN_TARGET"
command -v rustup >/dev/null || fail "no rustup: the Windows std comes from 'rustup target add $WIN_TARGET'"
if ! rustup target list --installed | grep -qx "$WIN_TARGET"; then
    rustup target add "$WIN_TARGET" </dev/null || fail "rustup target add $WIN_TARGET failed"
fi

WINE=$(command -v wine64 || { [ -x /usr/lib/wine/wine64 ] && echo /usr/lib/wine/wine64; } || command -v wine) ||
    fail "no wine64 after installing wine64"
WINESERVER=$(command -v wineserver || { [ -x /usr/lib/wine/wineserver64 ] && echo /usr/lib/wine/wineserver64; }) ||
    fail "no wineserver after installing wine64"
echo "wine: $WINE ($("$WINE" --version 2>/dev/null || echo '?'))"

target_dir=$(cargo metadata --format-version 1 --no-deps |
    python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
out=$target_dir/windows-check
rm -rf "$out"
mkdir -p "$out/tests"
tmp=$(mktemp -d /tmp/glfx-windows-check.XXXXXX)
xvfb=""
cleanup() {
    if [ -n "${WINEPREFIX:-}" ] && [ -d "$WINEPREFIX" ]; then
        "$WINESERVER" -k 2>/dev/null || true
    fi
    [ -n "$xvfb" ] && kill "$xvfb" 2>/dev/null || true
    rm -rf "$tmp"
}
trap cleanup EXIT

# ---- 2. cross-build: one profile (release) and one feature set (glfx-gl/bundled) for both, so
# the demo build after the tests' reuses every dependency and compiles only the demo crate.
say "cross-build: the GL test binaries (cargo test --release --no-run --target $WIN_TARGET -p glfx-tests)"
cargo test --release --no-run --target "$WIN_TARGET" -p glfx-tests --features glfx-gl/bundled \
    --message-format=json-render-diagnostics >"$out/tests-build.json" ||
    fail "cross-building the test binaries failed (see the compiler output above)"
python3 - "$out/tests-build.json" >"$out/test-binaries.txt" <<'EOF'
import json, sys
for line in open(sys.argv[1]):
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m.get("executable") and m["profile"]["test"]:
        print(m["target"]["name"] + "\t" + m["executable"])
EOF
[ -s "$out/test-binaries.txt" ] || fail "cargo listed no test binaries"

say "cross-build: glfx.exe (cargo build --release --target $WIN_TARGET -p glfx --features glfx/bundled)"
cargo build --release --target "$WIN_TARGET" -p glfx --features glfx/bundled ||
    fail "cross-building glfx.exe failed"
exe_dir=$target_dir/$WIN_TARGET/release
[ -f "$exe_dir/glfx.exe" ] || fail "no $exe_dir/glfx.exe after the build"

say "the Wine-only stub bcryptprimitives.dll (mingw)"
stub=$out/bcryptprimitives.dll
x86_64-w64-mingw32-gcc -shared -O2 -s -o "$stub" scripts/wine/bcryptprimitives.c scripts/wine/bcryptprimitives.def \
    -ladvapi32 || fail "building the stub DLL failed"
# Next to every .exe that runs under Wine (the tests' folder is deps/).
cp "$stub" "$exe_dir/"
cut -f2 "$out/test-binaries.txt" | xargs -n1 dirname | sort -u | while read -r d; do cp "$stub" "$d/"; done

# ---- 3. Xvfb and a fresh Wine prefix
say "Xvfb and a fresh Wine prefix"
Xvfb -displayfd 3 -screen 0 1280x720x24 -nolisten tcp 3>"$tmp/display" >"$out/xvfb.log" 2>&1 &
xvfb=$!
for _ in $(seq 100); do [ -s "$tmp/display" ] && break; sleep 0.1; done
[ -s "$tmp/display" ] || { show_log "$out/xvfb.log"; fail "Xvfb did not start"; }
export DISPLAY=:$(head -n1 "$tmp/display")
export WINEPREFIX=$tmp/wineprefix WINEARCH=win64 WINEDEBUG=-all
# No Mono or Gecko install prompts (nothing here uses .NET or HTML).
export WINEDLLOVERRIDES="mscoree,mshtml="
unset GLFX_ASSETS
mkdir -p "$WINEPREFIX"
timeout 300 "$WINE" wineboot --init </dev/null >"$out/wineboot.log" 2>&1 ||
    { show_log "$out/wineboot.log"; fail "wineboot --init failed"; }
timeout 120 "$WINESERVER" -w || fail "the Wine server did not settle after wineboot"

# Runs a Windows program under Wine with a time limit; output in $1.
wine_run() {
    local log=$1 limit=$2
    shift 2
    timeout "$limit" "$WINE" "$@" </dev/null >"$log" 2>&1
}

# ---- 4. the GL tests under Wine
say "the GL tests under Wine ($(wc -l <"$out/test-binaries.txt") binaries)"
total=0
summary=$out/tests-summary.txt
: >"$summary"
while IFS=$'\t' read -r name bin; do
    log=$out/tests/$name.log
    t0=$SECONDS
    if ! wine_run "$log" 900 "$bin"; then
        show_log "$log"
        fail "test binary '$name' failed under Wine (exit status above; log $log)"
    fi
    results=$(grep '^test result:' "$log" || true)
    [ -n "$results" ] || { show_log "$log"; fail "test binary '$name' printed no test result under Wine"; }
    passed=$(sed -n 's/.* \([0-9]*\) passed.*/\1/p' <<<"$results" | awk '{s += $1} END {print s + 0}')
    ignored=$(sed -n 's/.* \([0-9]*\) ignored.*/\1/p' <<<"$results" | awk '{s += $1} END {print s + 0}')
    # egl_host.rs is #![cfg(target_os = "linux")]: on Windows its binary has no tests, as intended.
    if [ "$passed" -eq 0 ] && [ "$name" != egl_host ]; then
        show_log "$log"
        fail "test binary '$name' ran no tests under Wine"
    fi
    printf '%-16s %3d passed %2d ignored %4ds\n' "$name" "$passed" "$ignored" $((SECONDS - t0)) | tee -a "$summary"
    total=$((total + passed))
done <"$out/test-binaries.txt"
echo "tests passed under Wine: $total" | tee -a "$summary"

# ---- 5. glfx.exe from the build folder: headless screenshot, then a small bench
say "glfx.exe --headless --frames 5 --screenshot (build folder, under Wine)"
wine_run "$out/demo-build.log" 600 "$exe_dir/glfx.exe" --headless --frames 5 -w $W -h $H $AA \
    --screenshot "$out/windows-build.png" || { show_log "$out/demo-build.log"; fail "glfx.exe --headless failed under Wine"; }
cat "$out/demo-build.log"
grep -q 'video driver: windows' "$out/demo-build.log" ||
    fail "glfx.exe --headless did not use a hidden window on SDL's windows driver"
[ -s "$out/windows-build.png" ] || fail "glfx.exe wrote no screenshot"

say "glfx.exe bench (small, under Wine)"
wine_run "$out/bench.log" 600 "$exe_dir/glfx.exe" bench --scene spheres -w 320 -h 180 --frames 3 ||
    { show_log "$out/bench.log"; fail "glfx.exe bench failed under Wine"; }
grep -q '^glfx bench |' "$out/bench.log" || { show_log "$out/bench.log"; fail "glfx.exe bench printed no table"; }
grep '^glfx bench |' "$out/bench.log"

# ---- 6. the release archives, unpacked and run from a folder with no source tree beside it
say "package both platforms (scripts/package.sh)"
bash scripts/package.sh all | tee "$out/package.log"
tarball=$(grep '\.tar\.gz$' "$out/package.log" | tail -n1)
zipfile=$(grep '\.zip$' "$out/package.log" | tail -n1)
[ -f "$tarball" ] && [ -f "$zipfile" ] || fail "scripts/package.sh made no tarball and zip"

# Checks that a packaged run found the assets inside its own folder.
assets_from_package() {
    local log=$1
    grep -q '^assets: .*(next to the executable)$' "$log" ||
        { show_log "$log"; fail "the packaged demo did not use the assets next to its executable"; }
    ! grep -q '^warning:' "$log" || { show_log "$log"; fail "the packaged demo printed a warning"; }
}

say "the Linux tarball, unpacked in a temporary folder, headless (no display)"
mkdir -p "$tmp/linux" "$tmp/cwd"
tar -C "$tmp/linux" -xzf "$tarball"
lin_bin=$(find "$tmp/linux" -maxdepth 2 -name glfx -type f)
[ -x "$lin_bin" ] || fail "no glfx in $tarball"
(cd "$tmp/cwd" && env -u DISPLAY -u WAYLAND_DISPLAY timeout 300 "$lin_bin" --headless --frames 5 -w $W -h $H $AA \
    --screenshot "$out/linux-package.png" </dev/null >"$out/demo-linux-package.log" 2>&1) ||
    { show_log "$out/demo-linux-package.log"; fail "the packaged Linux demo failed"; }
cat "$out/demo-linux-package.log"
grep -q 'video driver: offscreen' "$out/demo-linux-package.log" ||
    fail "the Linux headless demo did not use SDL's offscreen EGL driver"
assets_from_package "$out/demo-linux-package.log"

say "the Windows zip, unpacked in a temporary folder, headless under Wine"
mkdir -p "$tmp/windows"
unzip -q "$zipfile" -d "$tmp/windows"
win_exe=$(find "$tmp/windows" -maxdepth 2 -name glfx.exe -type f)
[ -f "$win_exe" ] || fail "no glfx.exe in $zipfile"
# Wine only: the zip has no stub DLL (Windows has the real one).
cp "$stub" "$(dirname "$win_exe")/"
(cd "$tmp/cwd" && wine_run "$out/demo-windows-package.log" 600 "$win_exe" --headless --frames 5 -w $W -h $H $AA \
    --screenshot "$out/windows-package.png") ||
    { show_log "$out/demo-windows-package.log"; fail "the packaged glfx.exe failed under Wine"; }
cat "$out/demo-windows-package.log"
assets_from_package "$out/demo-windows-package.log"

# ---- 7. screenshots
say "screenshots: Windows (Wine) against Linux, same commit, ${W}x$H"
metric() { compare -metric "$1" "${@:2}" null: 2>&1 || true; }
[ "$(identify -format %wx%h "$out/windows-build.png")" = "$(identify -format %wx%h "$out/linux-package.png")" ] ||
    fail "the screenshots differ in size"
exact=$(metric AE "$out/windows-package.png" "$out/windows-build.png")
echo "windows package vs build folder: $exact pixels differ"
[ "${exact%% *}" = 0 ] || fail "the packaged glfx.exe rendered another picture than the build folder's ($exact pixels)"
ae=$(metric AE "$out/windows-build.png" "$out/linux-package.png")
pae=$(metric PAE "$out/windows-build.png" "$out/linux-package.png")
rmse=$(metric RMSE "$out/windows-build.png" "$out/linux-package.png")
ae=${ae%% *}
pae_norm=$(sed -n 's/.*(\(.*\)).*/\1/p' <<<"$pae")
[[ $ae =~ ^[0-9]+$ ]] && [ -n "$pae_norm" ] || fail "could not compare the screenshots (AE '$ae', PAE '$pae')"
echo "windows vs linux: $ae of $((W * H)) pixels differ; peak $pae; RMSE $rmse" | tee "$out/screenshot-compare.txt"
[ $((ae * 1000)) -le $((MAX_DIFF_PERMILLE * W * H)) ] ||
    fail "Windows and Linux screenshots differ in $ae pixels (allowed: $MAX_DIFF_PERMILLE per mille of $((W * H)))"
python3 -c "import sys; sys.exit(0 if float('$pae_norm') <= $MAX_PAE else 1)" ||
    fail "Windows and Linux screenshots differ by a peak of $pae_norm of full scale (allowed $MAX_PAE, 4/255)"

say "OK: $total tests passed under Wine, headless demo and bench ran, packages ran from $tmp, screenshots within tolerance"
echo "outputs: $out"
