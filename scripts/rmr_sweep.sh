#!/usr/bin/env bash
# The experiments of the RMR* paper's Section VI on mopl's seven cube tasks: RMR* over the
# size steps n (N_c = 10n, N_i = 100n, N_t = n), RMR* at the largest step without
# post-processing, and PTR with and without it; then `mopl report rmr` turns the reports into
# the BENCHMARKS.md section between the RMR* markers and the charts in docs/.
#
#   scripts/rmr_sweep.sh                      n = 1 … 25 and 30 runs each, as the paper
#                                             (many hours on 2 cores)
#   NS="1 2 3 5 7 10 15 20 25" scripts/rmr_sweep.sh    the committed figures (about an hour)
#
# Every run builds its own roadmap, two runs at a time (JOBS=1: one at a time, each with all
# the cores, about twice as long). Run it on a quiet machine: the roadmap and query times are
# wall-clock times.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

ns=${NS:-$(seq -s ' ' 1 25)}
runs=${RUNS:-30}
# PTR's costs spread widely (its standard error at 30 runs is about 3 on the regrasp tasks)
# and a run takes a fraction of a second: more runs make Table II's ratios worth reading.
ptr_runs=${PTR_RUNS:-200}
timeout=${TIMEOUT:-120}
jobs=()
if [[ -n ${JOBS:-} ]]; then
    jobs=(--jobs "$JOBS")
fi
out=target/benchmarks/rmr
rm -rf "$out"
mkdir -p "$out" docs

# The commit the binary is built from (the runs take hours; later edits are not in it).
commit=$(git rev-parse --short HEAD)
# Untracked sources count too: the binary is built from them.
if [[ -n $(git status --porcelain -- '*.rs' '*.ron' '*.toml' '*.urdf') ]]; then
    commit="$commit (with uncommitted changes)"
fi
cargo build --release --quiet -p mopl-scenarios
mopl=target/release/mopl
rmr='planner: (kind: "rmr_star", params: (n: 25, transition_cost: 3.0, placements: ["upper", "box"])),'
largest=${ns##* }

# variant DIR SED-SCRIPT CHECK [RUNS]: the seven tasks edited by SED-SCRIPT (CHECK: a string the
# edit leaves), benched into DIR.
variant() {
    local dir=$out/$1 edit=$2 runs=${4:-$runs}
    mkdir -p "$dir"
    for k in 1 2 3 4 5 6 7; do
        local scene=$dir/rmr_cube_$k.ron
        sed "$edit" "mopl-scenarios/scenarios/rmr_cube_$k.ron" > "$scene"
        grep -q "$3" "$scene" || { echo "$scene: the edit did not apply" >&2; exit 1; }
        echo "== $1, task $k: $runs runs" >&2
        "$mopl" bench "$scene" --runs "$runs" --timeout "$timeout" "${jobs[@]}" \
            --json "$dir/rmr_cube_$k.json" >&2
    done
}

for n in $ns; do
    variant "n$n" "s/n: 25,/n: $n,/" "n: $n,"
done
variant rmr_raw "s/n: 25,/n: $largest, shortcuts: 0,/" "shortcuts: 0"
ptr='planner: (kind: "ptr", params: (transition_cost: 3.0, placements: ["upper", "box"])),'
ptr_raw='planner: (kind: "ptr", params: (transition_cost: 3.0, shortcuts: 0, placements: ["upper", "box"])),'
variant ptr "s|${rmr//\[/\\[}|$ptr|" 'kind: "ptr"' "$ptr_runs"
variant ptr_raw "s|${rmr//\[/\\[}|$ptr_raw|" 'shortcuts: 0' "$ptr_runs"

section=$out/section.md
{
    echo "<!-- rmr: begin (scripts/rmr_sweep.sh writes this section) -->"
    echo "## RMR* and PTR: the RMR* paper's Section VI"
    echo
    echo "Made by \`NS=\"$ns\" RUNS=$runs PTR_RUNS=$ptr_runs scripts/rmr_sweep.sh\` at commit $commit, timeout $timeout s per run."
    echo
    "$mopl" report rmr "$out" --figures docs
    echo "<!-- rmr: end -->"
} > "$section"

# Replace the section in BENCHMARKS.md, or append it.
if grep -q '<!-- rmr: begin' BENCHMARKS.md; then
    awk -v file="$section" '
        /<!-- rmr: begin/ { while ((getline line < file) > 0) print line; skip = 1; next }
        /<!-- rmr: end/ { skip = 0; next }
        !skip { print }
    ' BENCHMARKS.md > "$out/BENCHMARKS.md"
    mv "$out/BENCHMARKS.md" BENCHMARKS.md
else
    { echo; cat "$section"; } >> BENCHMARKS.md
fi
echo "BENCHMARKS.md and docs/rmr_*.svg written" >&2
