#!/usr/bin/env bash
# Prints every C/C++ function longer than a limit (default 60 lines) and every source file longer
# than another (default 500 lines) under the given paths (default src/); exits 1 if it printed
# any. Functions and their first and last lines come from universal-ctags (scripts/setup-debian.sh
# installs it); a lambda counts as part of the function it is written in. Without universal-ctags
# the check is skipped (exit 77, which ctest reports as a skip).
# Usage: check-function-length.sh [--function-lines N] [--file-lines N] [PATH...]
set -euo pipefail
function_limit=60
file_limit=500
while [ $# -gt 0 ]; do
  case "$1" in
    --function-lines) function_limit=$2; shift 2 ;;
    --file-lines) file_limit=$2; shift 2 ;;
    --) shift; break ;;
    -*) echo "check-function-length: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
[ $# -gt 0 ] || set -- "$(dirname "$0")/../src"

if ! ctags --version 2> /dev/null | grep -q "Universal Ctags"; then
  echo "check-function-length: skipped: universal-ctags is not installed" \
       "(apt-get install universal-ctags)"
  exit 77
fi

mapfile -t files < <(find "$@" -type f \( -name '*.c' -o -name '*.h' -o -name '*.cpp' \
                       -o -name '*.hpp' \) | sort)
[ ${#files[@]} -gt 0 ] || { echo "check-function-length: no sources under $*" >&2; exit 2; }

long_files=$(wc -l "${files[@]}" | awk -v limit="$file_limit" \
  '$2 != "total" && $1 > limit { printf "%s: %d lines (file limit %d)\n", $2, $1, limit }')

# One tag per function definition: file, first line, last line, scope, name. Headers are C++.
long_functions=$(ctags -x --langmap=C++:+.h --kinds-c++=f --kinds-c=f --fields=+ne \
    --_xformat='%{input}	%{line}	%{end}	%{scope}	%{name}' -o - "${files[@]}" |
  awk -F'\t' -v limit="$function_limit" '
    $5 !~ /^__anon/ && $3 != "" && $3 - $2 + 1 > limit {
      scope = $4
      gsub(/__anon[0-9a-f]+(::)?/, "", scope)   # anonymous namespaces
      sub(/::$/, "", scope)
      printf "%s:%d: %s%s%s: %d lines (function limit %d)\n", $1, $2, scope,
             (scope == "" ? "" : "::"), $5, $3 - $2 + 1, limit
    }' | sort -t: -k1,1 -k2,2n)

[ -z "$long_files" ] || echo "$long_files"
[ -z "$long_functions" ] || echo "$long_functions"
count_files=$(printf '%s' "$long_files" | grep -c . || true)
count_functions=$(printf '%s' "$long_functions" | grep -c . || true)
echo "check-function-length: ${count_files} files over ${file_limit} lines," \
     "${count_functions} functions over ${function_limit} lines"
[ "$count_files" -eq 0 ] && [ "$count_functions" -eq 0 ]
