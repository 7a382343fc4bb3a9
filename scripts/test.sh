#!/usr/bin/env bash
# Builds everything and runs every test with ctest (output of failing tests shown).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${MOFB_BUILD_DIR:-build}
scripts/build.sh
ctest --test-dir "$build_dir" --output-on-failure --parallel "$(nproc)"
