#!/usr/bin/env bash
# Every shader variant the bench builds, through the Khronos reference front end
# (glslangValidator, Debian's glslang-tools): Mesa accepts some GLSL that NVIDIA's, AMD's and
# Intel's compilers reject. The demo writes each program's final stage sources (the ones handed
# to the driver) with GLFX_SHADER_DUMP; this script runs the bench on every scene, and every
# preset on the default scene, at 64x64, then validates each dumped stage as GLSL 4.30 core.
# A broken control shader must fail, so the check cannot pass by validating nothing.
# Usage: scripts/glsl_validate.sh      (GLFX_BIN=path/to/glfx to skip the build)
set -euo pipefail
cd "$(dirname "$0")/.."
command -v glslangValidator >/dev/null || { echo "FAIL: glslangValidator not found (apt-get install glslang-tools)"; exit 1; }
if [ -z "${GLFX_BIN:-}" ]; then
    cargo build -q -p glfx
    GLFX_BIN=${CARGO_TARGET_DIR:-target}/debug/glfx
fi
dump=$(mktemp -d)
trap 'rm -rf "$dump"' EXIT
export SDL_VIDEODRIVER=${SDL_VIDEODRIVER:-offscreen} GLFX_SHADER_DUMP=$dump
for scene in default spheres cube furnace lights; do
    "$GLFX_BIN" bench --scene "$scene" -w 64 -h 64 --frames 1 >/dev/null 2>"$dump.log" || { cat "$dump.log"; exit 1; }
done
# A moving camera, for the variants that run only on a frame with motion (motion blur's passes).
"$GLFX_BIN" bench --scene spheres -w 64 -h 64 --frames 1 --pan 0.1 >/dev/null 2>"$dump.log" || { cat "$dump.log"; exit 1; }
"$GLFX_BIN" bench --scene default -w 64 -h 64 --frames 1 --all-presets --plot "$dump/pareto.svg" >/dev/null 2>"$dump.log" \
    || { cat "$dump.log"; exit 1; }
rm -f "$dump/pareto.svg"
shopt -s nullglob
files=("$dump"/*.vert "$dump"/*.geom "$dump"/*.frag "$dump"/*.comp)
[ ${#files[@]} -ge 20 ] || { echo "FAIL: only ${#files[@]} shader stages were dumped"; exit 1; }
control=$(mktemp --suffix=.frag)
printf '#version 430 core\nout vec4 o;\nvoid main() { o = vec4(undeclared); }\n' >"$control"
if glslangValidator "$control" >/dev/null 2>&1; then
    echo "FAIL: glslangValidator accepted a broken control shader"; exit 1
fi
rm -f "$control"
failed=0
for f in "${files[@]}"; do
    if ! out=$(glslangValidator "$f" 2>&1); then
        failed=$((failed + 1))
        echo "== $(basename "$f")"
        echo "$out" | grep -E "ERROR|error" | head -n 10
    fi
done
echo "glslangValidator: ${#files[@]} stages, $failed rejected"
[ "$failed" -eq 0 ] || { echo "FAIL: the reference front end rejects $failed shader stages (line numbers: file k, line n is k*100000+n)"; exit 1; }
