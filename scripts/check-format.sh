#!/usr/bin/env bash
# Checks that every C and C++ source of the repository is formatted as .clang-format says, or
# with --fix formats them in place. The format is clang-format 14's (Debian 12): other versions
# format some constructs differently, so without clang-format 14 the check is skipped (exit 77,
# which ctest reports as a skip). scripts/setup-debian.sh installs it.
# Usage: check-format.sh [--fix] [SOURCE_DIR]
set -euo pipefail
fix=0
if [ "${1:-}" = "--fix" ]; then
  fix=1
  shift
fi
cd "${1:-$(dirname "$0")/..}"

formatter=""
for candidate in clang-format-14 clang-format; do
  if command -v "$candidate" > /dev/null &&
     "$candidate" --version | grep -q "version 14\."; then
    formatter=$candidate
    break
  fi
done
if [ -z "$formatter" ]; then
  echo "check-format: skipped: clang-format 14 is not installed (apt-get install clang-format-14)"
  exit 77
fi

# The sources: tracked files in a git checkout, else every file found (a source tarball). The
# frozen 1.0 headers of the ABI test are byte-for-byte copies of a release and stay as they were.
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.c' '*.h' '*.cpp' '*.hpp')
else
  mapfile -t files < <(find bench bindings examples include src tests tools -type f \
                         \( -name '*.c' -o -name '*.h' -o -name '*.cpp' -o -name '*.hpp' \) | sort)
fi
sources=()
for f in "${files[@]}"; do
  case "$f" in tests/abi/include-1.0/*) ;; *) sources+=("$f") ;; esac
done

if [ "$fix" = 1 ]; then
  "$formatter" -i "${sources[@]}"
  echo "check-format: formatted ${#sources[@]} files with $formatter"
  exit 0
fi
log=$(mktemp)
trap 'rm -f "$log"' EXIT
if ! "$formatter" --dry-run --Werror "${sources[@]}" 2> "$log"; then
  grep -E "^[^ ]+:[0-9]+:[0-9]+: error" "$log" | cut -d: -f1 | sort | uniq -c |
    awk '{ print "  " $2 ": " $1 " places" }'
  echo "check-format: these files differ from .clang-format; run scripts/check-format.sh --fix"
  exit 1
fi
echo "check-format: ${#sources[@]} files formatted as .clang-format says ($formatter)"
