#!/usr/bin/env bash
# Installs everything the tests need and runs every check: Rust (fmt, clippy,
# tests, the fuzz targets for a short time) and Python (ruff, pytest). Exits non-zero if anything fails or if
# pytest collects no test.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR=never

echo "== Rust: format, lints, tests"
cargo fmt --all --check
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo test -p hyperarm --locked
cargo test -p hyperarm-c --locked
for ex in crates/hyperarm/examples/*.rs; do cargo run -q -p hyperarm --profile test --example "$(basename "$ex" .rs)" --locked; done

echo "== Fuzz targets (fuzz/, docs/errors.md): replay the stored inputs, build, run each for a while"
# CI has only the stable toolchain: cargo fuzz passes -Z flags (coverage
# instrumentation), which RUSTC_BOOTSTRAP=1 allows on stable. No sanitizer:
# the core is safe Rust (unsafe_code = "deny") but for the SIMD intrinsics of
# lanes.rs, which the fuzz targets check bit for bit against the scalar
# path; a panic or abort is caught without one, and the build and the runs
# take half the time. A crash or a
# timeout of the fuzzer, or a stored input that panics, fails the script.
CARGO_FUZZ_VERSION=0.13.2
FUZZ_SECONDS="${HYPERARM_FUZZ_SECONDS:-20}"
if ! cargo fuzz --version >/dev/null 2>&1; then
    cargo install cargo-fuzz --locked --version "$CARGO_FUZZ_VERSION"
fi
(
    cd fuzz
    export RUSTC_BOOTSTRAP=1
    cargo test --locked --no-default-features
    cargo fuzz build -O --sanitizer none
    for target in $(cargo fuzz list); do
        # new inputs go to corpus/ (not committed); seeds/ is read
        mkdir -p "corpus/$target"
        cargo fuzz run -O --sanitizer none "$target" "corpus/$target" "seeds/$target" -- \
            -max_total_time="$FUZZ_SECONDS" -timeout=60 -print_final_stats=1
    done
)

echo "== Python: install with the test extras"
bash scripts/setup.sh test
# shellcheck disable=SC1091
. .venv/bin/activate

echo "== Browser for the viewer test (Debian's chromium)"
bash scripts/install-chromium.sh
export HYPERARM_REQUIRE_CHROMIUM=1

echo "== Python: lint"
ruff check .
ruff format --check .

echo "== Python: tests"
set +e
python -m pytest -q
rc=$?
set -e
if [ "$rc" -eq 5 ]; then
    echo "pytest collected no test: failing" >&2
    exit 1
fi
exit "$rc"
