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

# The programs around the library without debug information (CMakeLists.txt,
# MOFB_PROGRAMS_DEBUG_INFO): half their compile time; the library keeps it.
stage build scripts/build.sh -DMOFB_PROGRAMS_DEBUG_INFO=OFF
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
# debootstrap root, used and removed there (packaging/). Needs root; MOFB_TEST_PACKAGES=0 skips.
if [ "${MOFB_TEST_PACKAGES:-1}" = 0 ]; then
  echo "test.sh: package tests skipped (MOFB_TEST_PACKAGES=0)"
elif [ "$(id -u)" -ne 0 ]; then
  echo "test.sh: package tests skipped (they need root)"
else
  DEB_BUILD_OPTIONS="nocheck parallel=$(nproc)" \
    stage packages packaging/build-debs.sh "$build_dir/debs"
  stage install-test packaging/test-install-chroot.sh "$build_dir/debs" "$build_dir/chroot"
fi
echo "test.sh: every stage passed; wall times:"
printf '  %s\n' "${timings[@]}"
