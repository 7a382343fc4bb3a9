#!/usr/bin/env bash
# The paper's experiments end to end (docs/RESULTS.md): builds mofb-reproduce and the library,
# runs `mofb-reproduce discrete` (5 seeds; DST and Fruit Tree depth 6) and draws the
# front-versus-reference plots.
# Usage: scripts/reproduce.sh [OUT_DIR] [extra `mofb-reproduce discrete` options]
# The plots need Debian's python3-matplotlib for /usr/bin/python3 (installed here when
# running as root and it is missing).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/reproduce}
shift || true
build_dir=${MOFB_BUILD_DIR:-build}
# The tool and the library it links: no test, example or binding (scripts/test.sh builds those).
MOFB_BUILD_TARGETS=mofb_reproduce scripts/build.sh > /dev/null
if ! /usr/bin/python3 -c 'import matplotlib' 2> /dev/null && [[ $(id -u) == 0 ]]; then
  apt-get install -y -q python3-matplotlib > /dev/null
fi
# mofb-reproduce draws the plots itself when /usr/bin/python3 has matplotlib.
"$build_dir/tools/mofb-reproduce/mofb-reproduce" discrete --out "$out" "$@"
