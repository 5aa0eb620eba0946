#!/usr/bin/env bash
# The main job: install hyperarm and run the paper's simulation
# (5 x 6 arm tracking the spatial arc of eq. 27). Extra arguments go to
# `hyperarm track` (e.g. --out DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# shellcheck disable=SC1091
. .venv/bin/activate
if hyperarm track --help >/dev/null 2>&1; then
    exec hyperarm track "$@"
fi
hyperarm dh-table
hyperarm fk
