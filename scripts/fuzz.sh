#!/usr/bin/env bash
# Runs each libFuzzer target of fuzz/ for FUZZ_SECONDS (default 60): first over the kept
# regression inputs (fuzz/regressions/TARGET, every crash found so far), then fuzzing from
# the seed corpora: the project's scenes and test files, and Debian's assimp-testmodels glTF2
# models. New inputs collect in BUILD/corpus/TARGET between runs; a crash, leak or timeout
# writes its input to BUILD/crashes/ and fails the run.
#   usage: scripts/fuzz.sh BUILD   (a build configured with -DVITRUM_FUZZ=ON, targets built)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:?usage: scripts/fuzz.sh BUILD}
seconds=${FUZZ_SECONDS:-60}
assimp=/usr/share/assimp/models/glTF2

# The seeds a target starts from, one folder of copies each (libFuzzer reads folders).
seed() {
    local target=$1 pattern=$2 dir=$build/seeds/$1
    rm -rf "$dir" && mkdir -p "$dir"
    find scenes tests/data fuzz/seeds "$assimp" -type f -name "$pattern" -size -1024k -print0 |
        while IFS= read -r -d '' file; do
            cp "$file" "$dir/$(echo "$file" | tr '/' '_')"
        done
}
seed load_glb '*.glb'
seed load_gltf '*.gltf'
seed plan_scene '*.gltf'

status=0
for target in load_glb load_gltf plan_scene; do
    binary=$build/fuzz/fuzz_$target
    corpus=$build/corpus/$target
    crashes=$build/crashes
    mkdir -p "$corpus" "$crashes"
    regressions=(fuzz/regressions/$target/*)
    if [[ -e ${regressions[0]} ]]; then
        echo "fuzz: $target: ${#regressions[@]} regression inputs"
        "$binary" -rss_limit_mb=2048 -timeout=20 "${regressions[@]}" >"$build/$target-regressions.log" 2>&1 ||
            { echo "fuzz: $target: a regression input fails again:" >&2
              tail -40 "$build/$target-regressions.log" >&2; status=1; continue; }
    fi
    echo "fuzz: $target: fuzzing for ${seconds} s from $(ls "$build/seeds/$target" | wc -l) seeds"
    if "$binary" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=20 -max_len=65536 \
        -dict=fuzz/gltf.dict -print_final_stats=1 -artifact_prefix="$crashes/$target-" \
        "$corpus" "$build/seeds/$target" >"$build/$target.log" 2>&1; then
        grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$build/$target.log" |
            sed "s/^/fuzz: $target: /"
    else
        echo "fuzz: $target: failed; its input is in $crashes:" >&2
        grep -E "ERROR|SUMMARY|Test unit written" "$build/$target.log" >&2 || tail -40 "$build/$target.log" >&2
        status=1
    fi
done
exit $status
