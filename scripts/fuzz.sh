#!/usr/bin/env bash
# Runs every cargo-fuzz target for SECONDS each, one after the other, and prints per target the
# executions, the corpus size and whether it crashed; exits non-zero when any target crashed.
# Needs a nightly toolchain and cargo-fuzz (`cargo install cargo-fuzz`).
# Usage, from anywhere: scripts/fuzz.sh SECONDS
#
# Each target grows its corpus in fuzz/corpus/TARGET (ignored by git) and also reads its seeds,
# which libFuzzer never writes to: the repository's scenario files for `scenario`,
# fuzz/seeds/TARGET for the others. Crash inputs land in
# fuzz/artifacts/TARGET; libFuzzer's full output in fuzz/artifacts/TARGET/fuzz.log.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

if [[ $# -ne 1 || ! $1 =~ ^[1-9][0-9]*$ ]]; then
    echo "usage: $0 SECONDS   (fuzzing time per target, a positive whole number)" >&2
    exit 2
fi
seconds=$1

# Build all targets first, so that a build error shows before any time is spent fuzzing.
cargo +nightly fuzz build
mapfile -t targets < <(cargo +nightly fuzz list)

# The seed directories of a target, one a line.
seeds_of() {
    if [[ $1 == scenario ]]; then
        printf '%s\n' mopl-scenarios/scenarios examples/*/scenarios
    elif [[ -d fuzz/seeds/$1 ]]; then
        echo "fuzz/seeds/$1"
    fi
}

summary=()
crashed=0
for target in "${targets[@]}"; do
    corpus="fuzz/corpus/$target"
    artifacts="fuzz/artifacts/$target"
    log="$artifacts/fuzz.log"
    mkdir -p "$corpus" "$artifacts"
    mapfile -t seeds < <(seeds_of "$target")
    flags=(-max_total_time="$seconds" -print_final_stats=1)
    # A dictionary holds the words of the target's files: without one the fuzzer rarely gets
    # past the parser (RON for scenarios, JSON for plans) to the code behind it.
    if [[ -f fuzz/$target.dict ]]; then
        flags+=(-dict="fuzz/$target.dict")
    fi
    printf '\n==> %s: %ss, corpus %s, seeds %s\n' "$target" "$seconds" "$corpus" "${seeds[*]}"
    started=$SECONDS
    # libFuzzer exits non-zero on a crash, a timeout or running out of memory; the log says which.
    set +e
    cargo +nightly fuzz run "$target" "$corpus" "${seeds[@]}" -- "${flags[@]}" 2>&1 | tee "$log"
    rc=${PIPESTATUS[0]}
    set -e
    if [[ $rc -eq 0 ]]; then
        status="no crash"
    else
        unit=$(grep -ho 'Test unit written to .*' "$log" | tail -n 1 | cut -c22- || true)
        status="CRASH (exit $rc${unit:+, input $unit})"
        crashed=1
    fi
    execs=$(grep -ho 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
    files=$(find "$corpus" -type f | wc -l)
    summary+=("$(printf '%-9s %10s executions in %4ss, corpus %6s files: %s' "$target" \
        "${execs:-?}" "$((SECONDS - started))" "$files" "$status")")
done

printf '\n==> summary (%ss per target)\n' "$seconds"
printf '%s\n' "${summary[@]}"
exit "$crashed"
