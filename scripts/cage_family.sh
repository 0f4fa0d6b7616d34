#!/usr/bin/env bash
# The sphere-cage families of narrow passages: `mopl bench` on a bundled cage scenario and on
# instances of its family (`mopl generate FAMILY --seed K`), one run at a time, then one
# Markdown row: success, mean and median time over the family beside the bundled instance's.
#
#   scripts/cage_family.sh iiwa_cage        50 instances × 2 seeds, and 30 seeds of the bundled
#   INSTANCES=20 SEEDS=1 RUNS=10 scripts/cage_family.sh panda_cage      a quicker look
#   PLANNER='(kind: "mopl_rrt")' scripts/cage_family.sh iiwa_cage       other planner settings
#
# Needs jq. Run it on a quiet machine from a clean build: the figures are wall-clock times.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

family=${1:?usage: scripts/cage_family.sh iiwa_cage|panda_cage}
instances=${INSTANCES:-50}
seeds=${SEEDS:-2}
runs=${RUNS:-30}
planner=${PLANNER:-}
out=target/benchmarks/$family${planner:+-custom}
rm -rf "$out"
mkdir -p "$out"

cargo build --release --quiet -p mopl-scenarios
mopl=target/release/mopl

# Instance 0 is the bundled scenario; with PLANNER, every instance's planner line is replaced.
for k in $(seq 0 "$instances"); do
    "$mopl" generate "$family" --seed "$k" --out "$out/instance_$k.ron"
    if [[ -n $planner ]]; then
        sed -i "s|^    planner: .*|    planner: $planner,|" "$out/instance_$k.ron"
    fi
done
echo "== $family: bundled instance, $runs seeds" >&2
"$mopl" bench "$out/instance_0.ron" --runs "$runs" --threads 1 --json "$out/bundled.json" >&2
echo "== $family: $instances instances × $seeds seeds" >&2
for k in $(seq 1 "$instances"); do
    "$mopl" bench "$out/instance_$k.ron" --runs "$seeds" --threads 1 \
        --json "$out/instance_$k.json" 2>/dev/null | grep '^Success' >&2
done

# success, mean and median time of the solved runs among the records of the reports given.
summary() {
    jq -s -r '[.[].records[]] as $r
        | [$r[] | select(.valid) | .figures.total_s] | sort as $t
        | ($t | length) as $n
        | "\($n) of \($r | length) | "
          + (if $n == 0 then "– | –" else
              "\($t | add / $n * 1000 | round / 1000) s | "
              + "\((if $n % 2 == 1 then $t[$n / 2 | floor]
                    else ($t[$n / 2 - 1] + $t[$n / 2]) / 2 end) * 1000 | round / 1000) s"
            end)' "$@"
}
settings=$(grep -m1 '^    planner: ' "$out/instance_0.ron" | sed 's/^    planner: //; s/,$//')
echo "| \`$family\` | \`$settings\` | $(summary "$out/bundled.json") | $(summary "$out"/instance_[1-9]*.json) |"
