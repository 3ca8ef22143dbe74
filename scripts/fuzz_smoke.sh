#!/usr/bin/env bash
# Builds every cargo-fuzz target (fuzz/) and runs each for FUZZ_SECONDS (default 30) from the
# committed seed corpus, so the targets keep building and the seeds stay clean. Needs a nightly
# toolchain and cargo-fuzz (`cargo install cargo-fuzz`). New inputs go to a temporary folder;
# the committed corpus is only read. Exits non-zero on the first crash, hang or OOM.
# Usage: scripts/fuzz_smoke.sh [TARGET...]   (FUZZ_SECONDS=900 FUZZ_RUNS=1000000 for a long run)
set -euo pipefail
cd "$(dirname "$0")/../fuzz"
seconds=${FUZZ_SECONDS:-30}
runs=${FUZZ_RUNS:--1}
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(preprocess obj_scene gltf_scene texture cli hdr_image)
tdir=${CARGO_TARGET_DIR:-target}/fuzz
cargo +nightly fuzz build --target-dir "$tdir"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for t in "${targets[@]}"; do
    echo "== fuzz $t: ${seconds}s"
    mkdir -p "$work/$t" "artifacts/$t"
    rc=0
    cargo +nightly fuzz run --target-dir "$tdir" "$t" "$work/$t" "corpus/$t" -- \
        -rss_limit_mb=2048 -timeout=10 -max_len=65536 -max_total_time="$seconds" -runs="$runs" \
        -print_final_stats=1 >"$work/$t.log" 2>&1 || rc=$?
    grep -E "^(Done|stat::number_of_executed_units|stat::peak_rss_mb|SUMMARY)" "$work/$t.log" || true
    if [ "$rc" -ne 0 ]; then
        tail -n 40 "$work/$t.log"
        echo "FAIL: fuzz target $t found a crash (see fuzz/artifacts/$t/)"
        exit 1
    fi
done
echo "fuzz_smoke: OK"
