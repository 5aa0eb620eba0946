#!/usr/bin/env bash
# Installs everything the tests need and runs every check: Rust (fmt, clippy,
# tests, examples, the fuzz targets for a short time) and Python (ruff,
# pytest). Exits non-zero if anything fails or if pytest collects no test.
#
# Installed outside the project, when missing (said again when it happens):
# - cargo-fuzz, with `cargo install` into ~/.cargo/bin;
# - Debian's chromium, with apt-get (root or sudo), for the viewer test.
# Set HYPERARM_NO_SYSTEM_INSTALL=1 to refuse both (the script then fails
# where one of them is missing).
#
# The screen shows one line per step and a summary of each; the full output
# of every step goes to $HYPERARM_LOG_DIR (default: target/test-logs/), one
# file per step, and the end of a failing step's log is shown on screen.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR=never
LOG_DIR="${HYPERARM_LOG_DIR:-target/test-logs}"
mkdir -p "$LOG_DIR"
LOG_DIR="$(cd "$LOG_DIR" && pwd)"
rm -f "$LOG_DIR"/*.log
STEP=0

# step NAME CMD...: runs CMD with its output in $LOG_DIR/NN-NAME.log; prints
# one line with the result and the time taken; on failure the log's last
# 40 lines, then exits with CMD's status.
step() {
    local name="$1"
    shift
    STEP=$((STEP + 1))
    local log
    log="$LOG_DIR/$(printf '%02d' "$STEP")-$name.log"
    local start=$SECONDS rc=0
    printf '%-44s ' "$name"
    "$@" >"$log" 2>&1 || rc=$?
    if [ "$rc" -eq 0 ]; then
        echo "ok ($((SECONDS - start)) s)"
    else
        echo "FAILED (exit $rc, $((SECONDS - start)) s); full log: $log"
        tail -n 40 "$log" | sed 's/^/    | /'
        exit "$rc"
    fi
    LAST_LOG="$log"
}

# summary PATTERN: the lines of the last step's log that match PATTERN, indented.
summary() {
    grep -E "$1" "$LAST_LOG" | sed 's/^/    /' || true
}

system_install() {
    if [ "${HYPERARM_NO_SYSTEM_INSTALL:-0}" = 1 ]; then
        echo "$1 is missing and HYPERARM_NO_SYSTEM_INSTALL=1 forbids installing it" >&2
        exit 1
    fi
}

echo "== Rust (logs: $LOG_DIR)"
step cargo-fmt cargo fmt --all --check
step cargo-clippy cargo clippy --workspace --all-targets --locked -- -D warnings
step cargo-test cargo test -p hyperarm --locked
step cargo-test-c-abi cargo test -p hyperarm-c --locked
summary '^test result:'
run_examples() {
    for ex in crates/hyperarm-examples/examples/*.rs; do
        echo "--- $(basename "$ex" .rs)"
        cargo run -q -p hyperarm-examples --profile test --example "$(basename "$ex" .rs)" --locked
    done
}
step rust-examples run_examples
summary '^--- '

echo "== Fuzz targets (fuzz/, docs/errors.md): replay the stored inputs, build, run each"
# CI has only the stable toolchain: cargo fuzz passes -Z flags (coverage
# instrumentation), which RUSTC_BOOTSTRAP=1 allows on stable. No sanitizer:
# the core is safe Rust (unsafe_code = "deny") but for the SIMD intrinsics of
# lanes.rs, which the fuzz targets check bit for bit against the scalar
# path; a panic or abort is caught without one, and the build and the runs
# take half the time. A crash or a timeout of the fuzzer, or a stored input
# that panics, fails the script. libFuzzer's progress lines and warnings
# (e.g. about the missing sanitizer) are in the logs only.
CARGO_FUZZ_VERSION=0.13.2
FUZZ_SECONDS="${HYPERARM_FUZZ_SECONDS:-20}"
if ! cargo fuzz --version >/dev/null 2>&1; then
    system_install cargo-fuzz
    echo "installing cargo-fuzz $CARGO_FUZZ_VERSION into ~/.cargo/bin (outside the project)"
    step install-cargo-fuzz cargo install cargo-fuzz --locked --version "$CARGO_FUZZ_VERSION"
fi
export RUSTC_BOOTSTRAP=1
step fuzz-replay bash -c 'cd fuzz && cargo test --locked --no-default-features'
summary '^test result:'
step fuzz-build bash -c 'cd fuzz && cargo fuzz build -O --sanitizer none'
for target in $(cd fuzz && cargo fuzz list); do
    # new inputs go to corpus/ (not committed); seeds/ is read
    mkdir -p "fuzz/corpus/$target"
    step "fuzz-$target" bash -c "cd fuzz && cargo fuzz run -O --sanitizer none '$target' \
        'corpus/$target' 'seeds/$target' -- -max_total_time='$FUZZ_SECONDS' -timeout=60 \
        -print_final_stats=1"
    summary '^(stat::number_of_executed_units|Done [0-9]+ runs)'
done
unset RUSTC_BOOTSTRAP

echo "== Python"
step python-install bash scripts/setup.sh test
# shellcheck disable=SC1091
. .venv/bin/activate

if ! command -v chromium >/dev/null 2>&1 && ! command -v chromium-browser >/dev/null 2>&1; then
    system_install chromium
    echo "installing Debian's chromium with apt-get (system-wide) for the viewer test"
fi
step chromium bash scripts/install-chromium.sh
summary '^chromium:'
export HYPERARM_REQUIRE_CHROMIUM=1

step ruff-check ruff check .
step ruff-format ruff format --check .

printf '%-44s ' "pytest"
start=$SECONDS
set +e
python -m pytest -q >"$LOG_DIR/$(printf '%02d' $((STEP + 1)))-pytest.log" 2>&1
rc=$?
set -e
log="$LOG_DIR/$(printf '%02d' $((STEP + 1)))-pytest.log"
if [ "$rc" -eq 0 ]; then
    echo "ok ($((SECONDS - start)) s)"
    tail -n 1 "$log" | sed 's/^/    /'
elif [ "$rc" -eq 5 ]; then
    echo "FAILED: pytest collected no test; full log: $log"
    exit 1
else
    echo "FAILED (exit $rc, $((SECONDS - start)) s); full log: $log"
    # the short summary pytest prints at the end (-ra): failures and errors
    sed -n '/short test summary info/,$p' "$log" | sed 's/^/    | /'
    exit "$rc"
fi
