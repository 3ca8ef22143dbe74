#!/usr/bin/env bash
# Makes the release archives a user downloads and runs from any folder:
#   <target>/package/glfx-<version>-x86_64-linux.tar.gz   (glfx, built with the system's SDL2)
#   <target>/package/glfx-<version>-x86_64-windows.zip    (glfx.exe, SDL2 built in: `bundled`)
# Each holds the binary, `assets/` beside it (the demo looks next to its executable first, so the
# archive works wherever it is unpacked), the licence files and a short README.txt.
#
# Usage: scripts/package.sh [linux|windows|all]   (default all; prints the archives' paths)
# Needs: cargo; for windows the x86_64-pc-windows-gnu target, mingw-w64 and cmake (see
# scripts/windows_check.sh, which runs this and then runs both archives from a temporary folder).
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
case $what in linux | windows | all) ;; *) echo "usage: $0 [linux|windows|all]" >&2; exit 2 ;; esac

fail() { echo "FAIL (package): $*" >&2; exit 1; }
WIN_TARGET=x86_64-pc-windows-gnu
target_dir=$(cargo metadata --format-version 1 --no-deps |
    python3 -c 'import json, sys; print(json.load(sys.stdin)["target_directory"])')
version=$(sed -n 's/^version = "\(.*\)"$/\1/p' Cargo.toml | head -n1)
[ -n "$version" ] || fail "no version in Cargo.toml's [workspace.package]"
dist=$target_dir/package
mkdir -p "$dist"
for f in LICENSE-MIT LICENSE-APACHE assets/models/README.md; do
    [ -f "$f" ] || fail "$f is missing: the archives must carry the licences and the models' terms"
done
stage=$(mktemp -d "${TMPDIR:-/tmp}/glfx-package.XXXXXX")
trap 'rm -rf "$stage"' EXIT

# Copies what every archive holds beside the binary into $stage/$1.
common() {
    local dir=$stage/$1 bin=$2
    rm -rf "$dir"
    mkdir -p "$dir"
    cp LICENSE-MIT LICENSE-APACHE "$dir/"
    cp -r assets "$dir/assets"
    cat >"$dir/README.txt" <<EOF
glfx $version: a real-time OpenGL 4.3 renderer and its showcase demo.

Run:        $bin                  (a window; --help lists the options and keys)
Headless:   $bin --headless --frames 5 --screenshot out.png
Benchmark:  $bin bench --scene spheres

Needs an OpenGL 4.3 driver. The demo finds assets/ next to itself; GLFX_ASSETS=DIR is the
last place it looks. Licence: MIT or Apache-2.0 (LICENSE-MIT, LICENSE-APACHE). The scanned
models in assets/models carry their own terms (assets/models/README.md).
EOF
}

if [ "$what" != windows ]; then
    echo "== package: Linux (cargo build --release -p glfx)"
    cargo build --release -p glfx
    name=glfx-$version-x86_64-linux
    common "$name" ./glfx
    printf '%s\n' "Linux: needs the SDL2 runtime (Debian/Ubuntu: libsdl2-2.0-0) and Mesa or a GPU driver." \
        >>"$stage/$name/README.txt"
    install -m 755 "$target_dir/release/glfx" "$stage/$name/glfx"
    command -v strip >/dev/null || fail "no strip (binutils) to strip the packaged demo"
    strip "$stage/$name/glfx"
    tar -C "$stage" -czf "$dist/$name.tar.gz" "$name"
    echo "$dist/$name.tar.gz"
fi

if [ "$what" != linux ]; then
    echo "== package: Windows (cargo build --release --target $WIN_TARGET -p glfx --features glfx/bundled)"
    cargo build --release --target "$WIN_TARGET" -p glfx --features glfx/bundled
    exe=$target_dir/$WIN_TARGET/release/glfx.exe
    # The zip carries no DLLs: SDL2 is linked in (`bundled`) and mingw's runtime statically, so
    # glfx.exe may import only DLLs that every Windows 10/11 has.
    objdump=$(command -v x86_64-w64-mingw32-objdump || command -v objdump) || fail "no objdump to list glfx.exe's DLLs"
    imports=$("$objdump" -p "$exe" | sed -n 's/^[[:space:]]*DLL Name: //p' | tr 'A-Z' 'a-z' | sort -u)
    [ -n "$imports" ] || fail "could not read glfx.exe's imported DLLs"
    system='^(kernel32|kernelbase|ntdll|user32|gdi32|winmm|imm32|ole32|oleaut32|version|advapi32|setupapi|shell32|shlwapi|ws2_32|userenv|bcrypt|bcryptprimitives|msvcrt|opengl32|cfgmgr32|hid|dinput8|dwmapi|uxtheme|api-ms-win-.*)\.dll$'
    others=$(grep -Ev "$system" <<<"$imports" || true)
    [ -z "$others" ] || fail "glfx.exe needs DLLs that Windows does not ship: $(echo $others)"
    name=glfx-$version-x86_64-windows
    common "$name" glfx.exe
    printf '%s\n' "Windows: needs Windows 10 or 11 and a GPU driver with OpenGL 4.3 (no other DLLs)." \
        >>"$stage/$name/README.txt"
    sed -i 's/$/\r/' "$stage/$name/README.txt"
    cp "$exe" "$stage/$name/glfx.exe"
    strip=$(command -v x86_64-w64-mingw32-strip) || fail "no x86_64-w64-mingw32-strip (binutils-mingw-w64-x86-64)"
    "$strip" "$stage/$name/glfx.exe"
    rm -f "$dist/$name.zip"
    (cd "$stage" && zip -qr "$dist/$name.zip" "$name")
    echo "$dist/$name.zip"
fi
