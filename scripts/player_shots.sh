#!/usr/bin/env bash
# Remakes the player screenshots in docs/: `mopl plan SCENARIO --seed 1 --html`, then headless
# Chromium (Debian's `chromium`, offline) draws each page 40 % into its plan.
#
#   scripts/player_shots.sh                 kuka_table and mobile_blocked
#   scripts/player_shots.sh kuka_cabinet    any bundled scenarios
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

scenarios=("$@")
[ ${#scenarios[@]} -gt 0 ] || scenarios=(kuka_table mobile_blocked)
browser=${MOPL_CHROMIUM:-chromium}
command -v "$browser" >/dev/null || { echo "no $browser: install Debian's chromium" >&2; exit 1; }
out=target/player
mkdir -p "$out" docs

cargo build --release --quiet -p mopl-scenarios
for name in "${scenarios[@]}"; do
    target/release/mopl plan "$name" --seed 1 --html "$out/$name.html" >/dev/null
    "$browser" --headless --no-sandbox --disable-gpu --no-first-run \
        --disable-background-networking --proxy-server=127.0.0.1:9 \
        --user-data-dir="$PWD/$out/profile" --window-size=960,640 --virtual-time-budget=1500 \
        --screenshot="$PWD/docs/player_$name.png" "file://$PWD/$out/$name.html#t=0.4" 2>/dev/null
    echo "docs/player_$name.png"
done
