#!/bin/sh
# Checks that three lists of symbols agree:
#   1. the defined GLOBAL symbols in the shared library's dynamic symbol table (each must carry
#      one of the release nodes MOFB_1.0 .. MOFB_1.2),
#   2. the names in the linker version script,
#   3. the functions declared with MOFB_API in the public headers.
# Also checks the SONAME. Usage: check_symbols.sh LIBRARY MAP INCLUDE_DIR [INCLUDE_DIR...]
set -eu
lib=$1 map=$2
shift 2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

readelf --dyn-syms -W "$lib" |
  awk '$5 == "GLOBAL" && $7 != "UND" {print $8}' |
  grep -v '^MOFB_[0-9]' | sort -u > "$tmp/exported.raw"
# Every exported function carries a version from the script.
if grep -v -E '@@MOFB_1\.[012]$' "$tmp/exported.raw" > "$tmp/unversioned"; then
  echo "exported symbols without a MOFB_1.0, MOFB_1.1 or MOFB_1.2 version:"; cat "$tmp/unversioned"; exit 1
fi
sed 's/@@.*//' "$tmp/exported.raw" | sort -u > "$tmp/exported"

grep -o -E '^[[:space:]]+mofb_[a-z0-9_]+;' "$map" | tr -d ' \t;' | sort -u > "$tmp/map"

for dir in "$@"; do find "$dir" -name '*.h' -o -name '*.h.in'; done | sort -u |
  xargs cat | tr '\n' ' ' | grep -o -E 'MOFB_API[^;]*;' |
  grep -o -E 'mofb_[a-z0-9_]+[[:space:]]*\(' | tr -d ' (' | sort -u > "$tmp/headers"

status=0
if ! diff -u "$tmp/map" "$tmp/exported" > "$tmp/d1"; then
  echo "version script (-) and exported symbols (+) differ:"; cat "$tmp/d1"; status=1
fi
if ! diff -u "$tmp/headers" "$tmp/map" > "$tmp/d2"; then
  echo "header declarations (-) and version script (+) differ:"; cat "$tmp/d2"; status=1
fi
soname=$(readelf -d "$lib" | sed -n 's/.*Library soname: \[\(.*\)\].*/\1/p')
if [ "$soname" != "libmofb.so.1" ]; then
  echo "SONAME is '$soname', expected libmofb.so.1"; status=1
fi
if [ $status -eq 0 ]; then
  echo "symbol lists agree: $(wc -l < "$tmp/exported") functions, SONAME $soname"
fi
exit $status
