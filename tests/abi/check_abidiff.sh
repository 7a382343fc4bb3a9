#!/usr/bin/env bash
# The ABI gate: abidiff of the committed baseline (abidw of libmofb.so.1 1.0) against a built
# library. Any difference but an added function fails: abidiff's exit code is a bitmask
# (1 error, 2 usage, 4 change, 8 incompatible change) and layout changes behind pointers set
# only bit 4, so every non-zero code fails. Intended appends to versioned structs are
# suppressed in abidiff.suppr.
#
# The library is first read by abidw with the baseline's own options, and the two XML corpora
# are compared. (abidiff reading the ELF directly with --drop-private-types and
# --headers-dir2, as often recommended, filters out a field inserted into a public options
# struct as a "private type" change with abigail 2.2: check_gate_catches_breaks.py found it.)
# Usage: check_abidiff.sh LIBRARY SOURCE_DIR BUILD_DIR [BASELINE [SUPPRESSIONS]]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/abi_common.sh"
lib=$1 source_dir=$2 build_dir=$3 baseline=${4:-$here/libmofb.so.1.abi}
suppressions=${5:-$here/abidiff.suppr}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
headers=$work/include
stage_headers "$source_dir" "$build_dir" "$headers"
require_dwarf "$lib"

abi_corpus "$lib" "$headers" "$work/candidate.abi"
set +e
abidiff --no-added-syms --suppressions "$suppressions" "$baseline" "$work/candidate.abi" \
  > "$work/report.txt" 2>&1
rc=$?
set -e
cat "$work/report.txt"
if [ "$rc" -ne 0 ]; then
  echo "FAIL: abidiff exit code $rc: $(basename "$lib") is not ABI-compatible with the baseline"
  exit 1
fi
echo "PASS: $(basename "$lib") is ABI-compatible with $(basename "$baseline")"
