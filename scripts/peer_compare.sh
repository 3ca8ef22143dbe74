#!/usr/bin/env bash
# Side by side with the peer (three-d 0.19, glfx's own harness in peers/three-d) on the benchmark
# scene "spheres" at 1280x720: ROUNDS interleaved rounds (default 3) of every configuration, so
# a drift of the machine's speed hits all of them alike; prints the CPU, the medians over the
# rounds and the ratios to three-d. Only ratios from one run of this script count, and only for
# the CPU it names: llvmpipe's costs differ between CPUs (AVX2 gathers are slow on AMD Zen).
#
#   scripts/peer_compare.sh [ROUNDS] [FRAMES]      (default 3 rounds of 30 frames)
#
# Configurations:
#   three-d              shadow map redrawn every frame (the harness's default)
#   three-d static       --static-shadows: the map drawn once, main pass only
#   P1 glfx medium       --preset medium --lod 0 --effects shadows --dynamic-shadows: the
#                        peer's work (2048² map, one cascade, PCF; full detail; no post)
#   P1 glfx static       the same with the map kept (shadow caching)
#   P1b glfx default     the default preset (high) with everything it does by default:
#                        LOD 0.5 px, cached shadows, normal maps, bloom, scattering, flare, TAA
#   glfx medium default  --preset medium with its defaults (LOD 1 px, all effects, SMAA)
#   three-d, glfx's allocator   the peer with the allocator setting the demo makes for itself
#                        (MALLOC_TRIM_THRESHOLD_, demo/src/allocator.rs), so that the ratio
#                        does not rest on it: on this machine it does not speed three-d up
set -euo pipefail
rounds=${1:-3}
frames=${2:-30}
root=$(cd "$(dirname "$0")/.." && pwd)
peer_dir=${PEER_DIR:-$root/peers/three-d}
export SDL_VIDEODRIVER=${SDL_VIDEODRIVER:-offscreen}
export CARGO_TARGET_DIR_PEER=${CARGO_TARGET_DIR_PEER:-$root/target/peer-three-d}
out=${OUT:-$(mktemp -d)}

(cd "$peer_dir" && CARGO_TARGET_DIR=$CARGO_TARGET_DIR_PEER cargo build --release --locked -q)
(cd "$root" && cargo build --release -q -p glfx)
peer=$CARGO_TARGET_DIR_PEER/release/three-d-bench
demo=${CARGO_TARGET_DIR:-$root/target}/release/glfx

glfx() { # name, args...
    local name=$1
    shift
    "$demo" bench --scene spheres -w 1280 -h 720 --frames "$frames" --only-selected --json "$out/$name-$r.json" "$@" \
        >/dev/null 2>&1
}
for r in $(seq 1 "$rounds"); do
    echo "round $r of $rounds" >&2
    "$peer" --frames "$frames" 2>/dev/null | tail -1 >"$out/three-d-$r.json"
    glfx p1 --preset medium --lod 0 --effects shadows --dynamic-shadows
    "$peer" --frames "$frames" --static-shadows 2>/dev/null | tail -1 >"$out/three-d-static-$r.json"
    glfx p1-static --preset medium --lod 0 --effects shadows
    glfx p1b --preset high
    glfx medium --preset medium
    MALLOC_TRIM_THRESHOLD_=268435456 "$peer" --frames "$frames" 2>/dev/null | tail -1 >"$out/three-d-trim-$r.json"
done

python3 - "$out" "$rounds" <<'PY'
import json, statistics, sys
out, rounds = sys.argv[1], int(sys.argv[2])
def load(name):
    return [json.load(open(f"{out}/{name}-{r}.json")) for r in range(1, rounds + 1)]
def med(xs):
    return statistics.median(xs)
peer = load("three-d"); peer_static = load("three-d-static")
p_frame = med([p["median_ms"] for p in peer]); p_static = med([p["median_ms"] for p in peer_static])
cpu = load("p1")[0].get("cpu", {})
isa = " ".join(cpu.get("isa", []))
no512 = "" if "AVX-512F" in cpu.get("isa", []) else ", no AVX-512"
print(f"CPU: {cpu.get('model', 'unknown')}, {cpu.get('cores', '?')} cores, {isa}{no512}")
print(f"llvmpipe: {peer[0]['gl_renderer']}; {rounds} interleaved rounds; medians of the per-round medians\n")
print("| configuration | frame ms (per round) | median | shadow pass | main / lit pass | ratio to three-d |")
print("|---|---|---|---|---|---|")
def row(name, frames, shadow, main, ref, refname):
    per = ", ".join(f"{f:.1f}" for f in frames)
    print(f"| {name} | {per} | {med(frames):.1f} | {shadow} | {main} | {med(frames) / ref:.2f} ({refname}) |")
row("three-d", [p["median_ms"] for p in peer], f"{med([p['shadow_median_ms'] for p in peer]):.1f}",
    f"{med([p['main_median_ms'] for p in peer]):.1f}", p_frame, "itself")
peer_trim = load("three-d-trim")
row("three-d, glfx's allocator setting", [p["median_ms"] for p in peer_trim],
    f"{med([p['shadow_median_ms'] for p in peer_trim]):.1f}", f"{med([p['main_median_ms'] for p in peer_trim]):.1f}",
    p_frame, "three-d")
row("three-d --static-shadows", [p["median_ms"] for p in peer_static], "–",
    f"{med([p['main_median_ms'] for p in peer_static]):.1f}", p_static, "itself")
def pass_ms(reports, name):
    vals = [next((p["gpu_ms"] for p in rep["steps"][0]["passes"] if p["name"] == name), None) for rep in reports]
    vals = [v for v in vals if v is not None]
    return f"{med(vals):.1f}" if vals else "–"
for name, label, ref, refname in [
    ("p1", "P1 glfx medium, --lod 0, shadows redrawn", p_frame, "three-d"),
    ("p1-static", "P1 glfx medium, --lod 0, map kept", p_static, "three-d static"),
    ("p1b", "P1b glfx default (high)", p_frame, "three-d"),
    ("medium", "glfx medium with its defaults", p_frame, "three-d"),
]:
    reps = load(name)
    row(label, [r["steps"][0]["frame_ms"] for r in reps], pass_ms(reps, "shadow"), pass_ms(reps, "lit"), ref, refname)
print(f"\n(json files in {out})")
PY
