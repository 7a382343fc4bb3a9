#!/usr/bin/env bash
# Configures and builds libmofb, its tools, examples and tests into build/ (or $MOFB_BUILD_DIR);
# MOFB_BUILD_TARGETS (space-separated CMake targets) builds only those and what they need.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${MOFB_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" > "$build_dir.configure.log" 2>&1 ||
  { cat "$build_dir.configure.log"; exit 1; }
# shellcheck disable=SC2086 # the targets are words
cmake --build "$build_dir" --parallel "$(nproc)" ${MOFB_BUILD_TARGETS:+--target $MOFB_BUILD_TARGETS}
