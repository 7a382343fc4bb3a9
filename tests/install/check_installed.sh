#!/usr/bin/env bash
# Installs the build into a temporary prefix and uses it the way a user of the installed
# library does: the C and C++ examples compiled through pkg-config and run, and the Python package
# imported from the prefix's dist-packages with Debian's /usr/bin/python3.
# Usage: check_installed.sh BUILD_DIR SOURCE_DIR PYTHON
set -euo pipefail
build=$1 source=$2 python=$3
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT

cmake --install "$build" --prefix "$prefix" > "$prefix/install.log"
pc=$(find "$prefix" -name mofb.pc)
libdir=$(dirname "$(find "$prefix" -name 'libmofb.so.1' | head -1)")
[ -n "$pc" ] && [ -n "$libdir" ] || { echo "FAIL: mofb.pc or libmofb.so.1 not installed"; exit 1; }

# The .pc file names the configured prefix; point it at this one.
flags=$(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --define-variable=prefix="$prefix" \
        --cflags --libs mofb)
echo "pkg-config: $flags"
cc -std=c99 -Wall -Wextra -Werror -pedantic "$source/examples/c/extract_custom_env.c" $flags \
   -o "$prefix/extract_custom_env"
LD_LIBRARY_PATH=$libdir "$prefix/extract_custom_env" 3000 | tee "$prefix/example.out"
grep -q "recovered 8 of the 8 Pareto-optimal trade-offs" "$prefix/example.out"
c++ -std=c++17 -Wall -Wextra -Werror -pedantic "$source/examples/cpp/extract_custom_env.cpp" $flags \
   -o "$prefix/extract_custom_env_cpp"
LD_LIBRARY_PATH=$libdir "$prefix/extract_custom_env_cpp" 3000 | tee "$prefix/example_cpp.out"
grep -q "pretrained: recovered 8 of the 8 Pareto-optimal trade-offs" "$prefix/example_cpp.out"

site=$(dirname "$(find "$prefix" -path '*dist-packages/mofb/__init__.py')")
[ -n "$site" ] || { echo "FAIL: the mofb package was not installed"; exit 1; }
LD_LIBRARY_PATH=$libdir PYTHONPATH=$(dirname "$site") "$python" -c "
import mofb, sys
assert mofb.__file__.startswith('$prefix'), mofb.__file__
env = mofb.make('dst-convex')
print('python:', mofb.__version__, 'from', mofb.__file__, '-', env)
"
echo "installed library, C and C++ examples and Python package: OK"
