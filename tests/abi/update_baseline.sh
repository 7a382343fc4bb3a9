#!/usr/bin/env bash
# Regenerates the committed ABI baseline from a build (only on a release: see
# docs/api-stability.md). Usage: tests/abi/update_baseline.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/abi_common.sh"
build_dir=$(cd "${1:-$here/../../build}" && pwd)
lib=$(ls "$build_dir"/src/libmofb.so.1.*.* | head -1)
headers=$(mktemp -d)
trap 'rm -rf "$headers"' EXIT
stage_headers "$here/../.." "$build_dir" "$headers"
require_dwarf "$lib"
abi_corpus "$lib" "$headers" "$here/libmofb.so.1.abi"
echo "wrote $here/libmofb.so.1.abi from $lib ($(grep -c '<function-decl' "$here/libmofb.so.1.abi") functions)"
