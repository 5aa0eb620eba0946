#!/usr/bin/env bash
# Creates .venv (if missing) and installs hyperarm into it, with the extras
# named in $1 (e.g. "test"). Needs: python3 >= 3.9 with venv, a Rust toolchain.
set -euo pipefail
cd "$(dirname "$0")/.."
extras="${1:-}"
if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
# shellcheck disable=SC1091
. .venv/bin/activate
python -m pip install -q --disable-pip-version-check --upgrade "pip>=23" "maturin>=1.16,<2"
spec="."
[ -n "$extras" ] && spec=".[${extras}]"
python -m pip install -q --disable-pip-version-check --no-build-isolation "$spec"
