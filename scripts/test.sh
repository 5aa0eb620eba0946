#!/usr/bin/env bash
# Installs everything the tests need and runs every check: Rust (fmt, clippy,
# tests) and Python (ruff, pytest). Exits non-zero if anything fails or if
# pytest collects no test.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR=never

echo "== Rust: format, lints, tests"
cargo fmt --all --check
cargo clippy --workspace --all-targets --locked -- -D warnings
cargo test -p hyperarm --locked
for ex in crates/hyperarm/examples/*.rs; do cargo run -q -p hyperarm --profile test --example "$(basename "$ex" .rs)" --locked; done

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
