#!/usr/bin/env bash
# Creates .venv (if missing) and installs hyperarm into it, with the extras
# named in $1 (e.g. "test"). Needs: python3 >= 3.9 with venv, a Rust toolchain.
#
# Says what it does, one line per stage; the build (the Rust core, about
# 2-3 minutes the first time) prints a line every HYPERARM_HEARTBEAT seconds
# (default 15) while it runs. The installer's full output is in
# .venv/install.log; its end is shown if the install fails.
set -euo pipefail
cd "$(dirname "$0")/.."
extras="${1:-}"
heartbeat="${HYPERARM_HEARTBEAT:-15}"
if [ ! -x .venv/bin/python ]; then
    echo "setup: creating .venv with $(command -v python3)"
    python3 -m venv .venv
fi
# shellcheck disable=SC1091
. .venv/bin/activate
log=.venv/install.log
: >"$log"

# run LABEL CMD...: runs CMD with its output appended to $log, printing LABEL,
# then a line every $heartbeat s until it ends; on failure the log's end.
run() {
    local label="$1"
    shift
    local start=$SECONDS
    echo "setup: $label"
    "$@" >>"$log" 2>&1 &
    local pid=$!
    # a background job ignores Ctrl-C: stop it with the script
    trap 'kill "$pid" 2>/dev/null; exit 130' INT TERM
    while kill -0 "$pid" 2>/dev/null; do
        local waited=0
        while [ "$waited" -lt "$heartbeat" ] && kill -0 "$pid" 2>/dev/null; do
            sleep 1
            waited=$((waited + 1))
        done
        if kill -0 "$pid" 2>/dev/null; then
            echo "setup:   still working ($((SECONDS - start)) s)"
        fi
    done
    local rc=0
    wait "$pid" || rc=$?
    trap - INT TERM
    if [ "$rc" -ne 0 ]; then
        echo "setup: FAILED (exit $rc): $label; the end of $log:" >&2
        tail -n 30 "$log" | sed 's/^/    | /' >&2
        exit "$rc"
    fi
    echo "setup:   done ($((SECONDS - start)) s)"
}

run "installing the build tools (pip, maturin)" \
    python -m pip install --disable-pip-version-check --upgrade "pip>=23" "maturin>=1.16,<2"
spec="."
[ -n "$extras" ] && spec=".[${extras}]"
run "building and installing hyperarm$([ -n "$extras" ] && echo " with [$extras]") (compiles the Rust core: 2-3 minutes the first time)" \
    python -m pip install --disable-pip-version-check --no-build-isolation "$spec"
