#!/usr/bin/env bash
# Installs Debian's chromium (used by tests/test_viz.py to open the HTML viewer
# headless) unless a chromium binary is already on PATH. Needs root (or sudo)
# and apt-get; exits 0 if chromium is present or was installed, 1 otherwise.
set -euo pipefail
for exe in chromium chromium-browser; do
    if command -v "$exe" >/dev/null 2>&1; then
        echo "chromium: found $(command -v "$exe")"
        exit 0
    fi
done
if ! command -v apt-get >/dev/null 2>&1; then
    echo "chromium: not on PATH and apt-get is not available; install it by hand" >&2
    exit 1
fi
sudo=""
if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then
        sudo="sudo"
    else
        echo "chromium: not on PATH; installing it needs root (or sudo)" >&2
        exit 1
    fi
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends chromium
command -v chromium >/dev/null 2>&1 || { echo "chromium: install failed" >&2; exit 1; }
echo "chromium: installed $(command -v chromium)"
