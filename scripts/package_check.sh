#!/usr/bin/env bash
# The crates as a Rust user gets them: `cargo publish --dry-run --workspace` (every publishable
# crate packaged in dependency order and built from its package, the local ones standing in for
# the registry), then each library's package list against the size budget, with no test assets
# or screenshots in it. Where the dry run cannot reach the registry, `cargo package --offline`
# packages and verifies from the local cache instead, and says so.
# Every shader that `include_str!` embeds is in its package: both build each crate from its
# packaged files alone, so a missing one fails to compile.
#
#   scripts/package_check.sh            (run by .ci/run)
set -euo pipefail
cd "$(dirname "$0")/.."
budget=$((2 * 1024 * 1024)) # bytes per library crate
libs=(glfx-core glfx-gl glfx-effects)

# The dry run builds each crate against its dependencies' packages, taken from a temporary
# registry. Cargo treats a registry crate of a given version as immutable: it reuses the folder it
# unpacked before ($CARGO_HOME/registry/src/-<hash>/NAME-VERSION, the hash of the temporary
# registry's path) and the artifacts it built from it (in the target folder). A second run from
# the same checkout path at an unchanged version then builds the dependent crates against the
# previous run's sources. Remove this workspace's unpacked crates, their artifacts and cargo's
# packaging folder first, so the dry run verifies what is checked out.
cargo_home=${CARGO_HOME:-$HOME/.cargo}
read -r version target_dir < <(cargo metadata --format-version 1 --no-deps | python3 -c "
import json, sys
m = json.load(sys.stdin)
print(next(p['version'] for p in m['packages'] if p['name'] == 'glfx-core'), m['target_directory'])")
for c in "${libs[@]}" glfx; do
    rm -rf "$cargo_home"/registry/src/*/"$c-$version"
    u=${c//-/_}
    rm -rf "$target_dir"/debug/.fingerprint/"$c"-* "$target_dir"/debug/deps/lib"$u"-* "$target_dir"/debug/deps/"$u"-*
done
rm -rf "$target_dir/package"

log=$(mktemp)
if cargo publish --dry-run --workspace --locked --allow-dirty >"$log" 2>&1; then
    echo "cargo publish --dry-run --workspace: ok"
elif grep -qiE 'failed to (get|download|query|update)|could not resolve|network|timed out|spurious' "$log"; then
    tail -n 5 "$log"
    echo "the dry run could not reach the registry: cargo package --workspace --offline instead"
    cargo package --workspace --locked --allow-dirty --offline
else
    cat "$log"
    echo "FAIL: cargo publish --dry-run --workspace"
    exit 1
fi
grep -E '^\s+Packaged' "$log" || true

for c in "${libs[@]}"; do
    files=$(cargo package --list --allow-dirty --locked -p "$c" 2>/dev/null)
    dir=$(cargo metadata --format-version 1 --no-deps | python3 -c "
import json, sys
print(next(p['manifest_path'] for p in json.load(sys.stdin)['packages'] if p['name'] == '$c').rsplit('/', 1)[0])")
    bytes=0
    while IFS= read -r f; do
        case "$f" in
        Cargo.toml.orig | .cargo_vcs_info.json | Cargo.lock) continue ;; # written by cargo
        *.png | *.jpg | *.jpeg | *.obj | *.ply | *.svg | *.gltf | *.glb | *.hdr | tests/*)
            echo "FAIL: $c packages $f (a test asset or screenshot)"
            exit 1
            ;;
        esac
        [ -f "$dir/$f" ] || { echo "FAIL: $c lists $f, which is not in $dir"; exit 1; }
        bytes=$((bytes + $(stat -c %s "$dir/$f")))
    done <<<"$files"
    n=$(wc -l <<<"$files")
    echo "$c: $n files, $bytes bytes (budget $budget)"
    [ "$bytes" -le "$budget" ] || { echo "FAIL: $c's package is over its size budget"; exit 1; }
done
