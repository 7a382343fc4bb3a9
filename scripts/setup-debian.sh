#!/usr/bin/env bash
# Installs the Debian 12 packages that building and testing libmofb needs. Run as root.
# Idempotent: it calls apt-get only when a package is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config         # toolchain
  ccache                                   # test.sh: the package build reuses the build's objects
  libeigen3-dev libopenblas-dev            # the core's linear algebra; BLAS with CPU dispatch
  libdnnl-dev                              # oneDNN: the GEMM backend (AVX-512 by CPU at run time)
  nlohmann-json3-dev zlib1g-dev            # checkpoint headers and checksums
  libcli11-dev                             # the CLI's command line
  libgtest-dev libgmock-dev libcmocka-dev  # test frameworks
  swig python3-dev python3-numpy           # the Python bindings (numpy.i ships with numpy)
  python3-pytest python3-matplotlib        # their tests, and mofb.plot / reproduce's figures
  abigail-tools                            # the ABI gate (abidw, abidiff)
  debhelper dh-python fakeroot lintian     # the Debian packages (packaging/)
  debootstrap                              # their install test in a fresh root
  clang libclang-rt-14-dev libomp-14-dev   # sanitizer and libFuzzer builds (test-sanitizers.sh)
  llvm valgrind                            # llvm-symbolizer for sanitizer reports; memcheck
  clang-format-14 universal-ctags          # the format and function-length checks (scripts/)
  libopenmpi-dev openmpi-bin python3-mpi4py # the MPI driver mofb-mpi and its tests
  libmujoco-dev libqhull-dev               # the MuJoCo environment plugin (plugins/mujoco); its
                                           # CMake target names libqhull_r's include directory
  chromium chromium-driver python3-selenium # the front explorer's tests in a real browser
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-debian: all ${#packages[@]} packages are installed"
  exit 0
fi
echo "setup-debian: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
