#!/usr/bin/env bash
# Writes an ABI baseline from a build, once per release (docs/api-stability.md): the 1.0
# baseline libmofb.so.1.abi is frozen; later releases add their own file.
# Usage: tests/abi/update_baseline.sh [BUILD_DIR [OUTPUT]]  (default output: libmofb.so.1.abi)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/abi_common.sh"
build_dir=$(cd "${1:-$here/../../build}" && pwd)
lib=$(ls "$build_dir"/src/libmofb.so.1.*.* | head -1)
headers=$(mktemp -d)
trap 'rm -rf "$headers"' EXIT
stage_headers "$here/../.." "$build_dir" "$headers"
require_dwarf "$lib"
out=${2:-$here/libmofb.so.1.abi}
abi_corpus "$lib" "$headers" "$out"
echo "wrote $out from $lib ($(grep -c '<function-decl' "$out") functions)"
