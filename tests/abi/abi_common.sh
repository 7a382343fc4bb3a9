# Shared by the ABI scripts: the public headers staged as they are installed (include/ plus the
# generated mofb/version.h), and the abigail options every comparison uses.
# shellcheck shell=bash

# stage_headers SOURCE_DIR BUILD_DIR DEST: DEST/mofb.h, DEST/mofb/*.h.
stage_headers() {
  mkdir -p "$3"
  cp -a "$1/include/." "$3/"
  rm -f "$3/mofb/version.h.in"
  cp "$2/include/mofb/version.h" "$3/mofb/version.h"
}

# abi_corpus LIB HEADERS OUT: the ABI corpus (abidw XML) of LIB: only the exported interfaces
# and the types the public headers define (the C++ core's types are private, whatever DWARF
# says about them), without paths, so that two builds in different directories compare equal.
abi_corpus() {
  abidw --headers-dir "$2" --drop-private-types --exported-interfaces-only --drop-undefined-syms \
    --no-corpus-path --no-show-locs --out-file "$3" "$1"
}

# require_dwarf LIB: abidiff passes silently on a stripped library, so refuse one.
require_dwarf() {
  if ! readelf -S "$1" | grep -q '\.debug_info'; then
    echo "FAIL: $1 has no .debug_info (build with RelWithDebInfo; never check a stripped library)"
    exit 1
  fi
}
