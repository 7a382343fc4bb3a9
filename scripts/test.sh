#!/usr/bin/env bash
# Builds everything and runs every test: ctest (output of failing tests shown), the sanitizer
# and valgrind runs, then the Debian package build and install test. Each stage prints its
# wall time, and a summary closes the run (CI must stay under 30 minutes on 2 cores).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${MOFB_BUILD_DIR:-build}
timings=()
stage() {  # stage NAME COMMAND...: runs COMMAND, records its wall time under NAME
  local name=$1 start=$SECONDS
  shift
  "$@"
  timings+=("$(printf '%-22s %5d s' "$name" $((SECONDS - start)))")
  echo "test.sh: $name took $((SECONDS - start)) s"
}

# The package stages (the end of this script) need root; MOFB_TEST_PACKAGES=0 skips them.
packages=1
if [ "${MOFB_TEST_PACKAGES:-1}" = 0 ]; then
  packages=0
  echo "test.sh: package tests skipped (MOFB_TEST_PACKAGES=0)"
elif [ "$(id -u)" -ne 0 ]; then
  packages=0
  echo "test.sh: package tests skipped (they need root)"
fi
# The install test's fresh Debian root is made now, in the background: debootstrap waits on the
# network most of its time, which the build stages overlap.
bootstrap_pid=""
if [ "$packages" = 1 ]; then
  mkdir -p "$build_dir"
  packaging/test-install-chroot.sh --bootstrap "$build_dir/chroot" > "$build_dir/bootstrap.log" 2>&1 &
  bootstrap_pid=$!
  trap '[ -z "$bootstrap_pid" ] || kill "$bootstrap_pid" 2> /dev/null || true' EXIT
fi

# The tests, examples and benchmarks without debug information (CMakeLists.txt,
# MOFB_TESTS_DEBUG_INFO): half their compile time; what the packages ship keeps it.
build_args=(-DMOFB_TESTS_DEBUG_INFO=OFF)
# The flags of the Debian package build (dpkg-buildflags with packaging/debian/rules'
# DEB_BUILD_MAINT_OPTIONS; debhelper appends CPPFLAGS), so that the tests run what the packages
# ship, and, through ccache, the package stage below takes the library's objects from this
# build instead of compiling them again: build-debs.sh builds in <tree>/build as this is
# <repository>/build, and ccache hashes paths relative to each tree (CCACHE_BASEDIR) and
# ignores the one flag that names the tree (-ffile-prefix-map=<tree>=.). docs/hardening.md,
# "CI's time". Without dpkg-buildflags or ccache, the build goes on without them.
ccache_env=()
if command -v dpkg-buildflags > /dev/null; then
  maint=$(sed -n 's/^export DEB_BUILD_MAINT_OPTIONS = //p' packaging/debian/rules)
  debflags() { DEB_BUILD_MAINT_OPTIONS=$maint dpkg-buildflags --get "$1"; }
  build_args+=("-DCMAKE_C_FLAGS=$(debflags CFLAGS) $(debflags CPPFLAGS)"
               "-DCMAKE_CXX_FLAGS=$(debflags CXXFLAGS) $(debflags CPPFLAGS)"
               "-DCMAKE_EXE_LINKER_FLAGS=$(debflags LDFLAGS)"
               "-DCMAKE_SHARED_LINKER_FLAGS=$(debflags LDFLAGS)"
               "-DCMAKE_MODULE_LINKER_FLAGS=$(debflags LDFLAGS)")
fi
if command -v ccache > /dev/null; then
  # The cache lives in the build directory: a fresh clone starts with an empty one.
  ccache_env=(CCACHE_DIR="$(mkdir -p "$build_dir" && cd "$build_dir" && pwd)/ccache"
              CCACHE_IGNOREOPTIONS='-ffile-prefix-map=*'
              CMAKE_C_COMPILER_LAUNCHER=ccache CMAKE_CXX_COMPILER_LAUNCHER=ccache)
  build_args+=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
stage build env "${ccache_env[@]}" CCACHE_BASEDIR="$PWD" scripts/build.sh "${build_args[@]}"
# ctest runs as many tests at once as there are CPUs, so a test's OpenMP threads share the CPUs
# with other tests, and OpenMP's default of spinning while it waits takes CPU time from them:
# passive waits made the ctest stage 173 s instead of 264 s, and a 2-thread training test
# 34 s instead of 65 s (docs/hardening.md, "CI's time"). Results do not depend on it.
export OMP_WAIT_POLICY=passive
stage ctest ctest --test-dir "$build_dir" --output-on-failure --parallel "$(nproc)"

# The suite again under AddressSanitizer + UndefinedBehaviorSanitizer (with the fuzz targets),
# ThreadSanitizer and valgrind (scripts/test-sanitizers.sh). MOFB_TEST_SANITIZERS=0 skips.
if [ "${MOFB_TEST_SANITIZERS:-1}" = 0 ]; then
  echo "test.sh: sanitizer runs skipped (MOFB_TEST_SANITIZERS=0)"
else
  for sanitizer in asan tsan valgrind; do
    stage "$sanitizer" scripts/test-sanitizers.sh "$sanitizer"
  done
fi

# The Debian packages: built the Debian way, checked by lintian, installed into a fresh
# debootstrap root, used and removed there (packaging/).
if [ "$packages" = 1 ]; then
  [ ${#ccache_env[@]} -eq 0 ] || env "${ccache_env[@]}" ccache --zero-stats > /dev/null
  DEB_BUILD_OPTIONS="nocheck parallel=$(nproc)" \
    stage packages env "${ccache_env[@]}" packaging/build-debs.sh "$build_dir/debs"
  if [ ${#ccache_env[@]} -gt 0 ]; then  # the build stage's objects the package build reused
    env "${ccache_env[@]}" ccache --print-stats | awk '
      $1 ~ /^(direct|preprocessed)_cache_hit$/ { hits += $2 } $1 == "cache_miss" { misses = $2 }
      END { printf "test.sh: ccache in the package build: %d hits, %d misses\n", hits, misses }'
  fi
  wait "$bootstrap_pid" || { cat "$build_dir/bootstrap.log"; exit 1; }
  bootstrap_pid=""
  stage install-test packaging/test-install-chroot.sh "$build_dir/debs" "$build_dir/chroot"
fi
echo "test.sh: every stage passed; wall times:"
printf '  %s\n' "${timings[@]}"
