#!/usr/bin/env bash
# Robots as users have them: the Franka Panda and the KUKA iiwa of pybullet_data, unchanged,
# in the sphere cage. Downloads the pybullet wheel from PyPI (it carries pybullet_data; about
# 100 MB, nothing installed), points scenarios at its URDFs (the Panda's meshes are named
# `package://meshes/…`, the iiwa's by relative paths), then checks, plans and validates one
# seed of each and benchmarks both, one run at a time.
#
#   scripts/pybullet_robots.sh            30 seeds each
#   RUNS=5 scripts/pybullet_robots.sh     a quicker look
#
# Needs pip and unzip. The iiwa runs with iiwa_cage's settings, the Panda with panda_cage's.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

runs=${RUNS:-30}
out=target/pybullet
mkdir -p "$out"
if [[ ! -d $out/pybullet_data ]]; then
    pip download --quiet --no-deps --dest "$out" pybullet
    unzip -q -o "$out"/pybullet-*.whl 'pybullet_data/franka_panda/*' 'pybullet_data/kuka_iiwa/*' -d "$out"
fi
data=$(cd "$out/pybullet_data" && pwd)

cargo build --release --quiet -p mopl-scenarios
mopl=target/release/mopl

# The bundled cage scenarios with the robot swapped for pybullet's files (paths are absolute,
# so the scenarios can live anywhere).
sed -e "s|urdf: \"panda\"|urdf: \"$data/franka_panda/panda.urdf\"|" \
    -e 's|name: "panda_cage"|name: "pybullet_panda_cage"|' \
    mopl-scenarios/scenarios/panda_cage.ron > "$out/panda_cage.ron"
sed -e "s|params: (urdf: \"iiwa14\", chain: (tip: \"iiwa_link_ee\")),|params: (urdf: \"$data/kuka_iiwa/model.urdf\", chain: (tip: \"lbr_iiwa_link_7\")),|" \
    -e 's|name: "iiwa_cage"|name: "pybullet_iiwa_cage"|' \
    mopl-scenarios/scenarios/iiwa_cage.ron > "$out/iiwa_cage.ron"

for robot in panda iiwa; do
    scenario=$out/${robot}_cage.ron
    echo "== pybullet's $robot" >&2
    "$mopl" check "$scenario"
    "$mopl" plan "$scenario" --seed 1 --out "$out/${robot}_plan.json"
    "$mopl" validate "$scenario" "$out/${robot}_plan.json"
    "$mopl" bench "$scenario" --runs "$runs" --threads 1 --json "$out/${robot}_bench.json"
done
