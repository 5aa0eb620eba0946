#!/usr/bin/env bash
# The main job: install hyperarm and run the paper's simulation
# (5 x 6 arm tracking the spatial arc of eq. 27). Extra arguments go to
# `hyperarm track` (e.g. --out DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# shellcheck disable=SC1091
. .venv/bin/activate
# a broken install fails here, loudly, rather than running something else
if ! version="$(hyperarm --version 2>&1)"; then
    echo "paper.sh: hyperarm is not working in .venv:" >&2
    echo "$version" | sed 's/^/    /' >&2
    echo "paper.sh: reinstall with 'rm -rf .venv && bash scripts/setup.sh'" >&2
    exit 1
fi
echo "== Running the paper's simulation with $version: hyperarm track $*"
exec hyperarm track "$@"
