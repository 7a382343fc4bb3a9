#!/usr/bin/env bash
# The install test: the built .deb files installed into a fresh Debian 12 root made by
# debootstrap, used there as a user would, then removed. Run as root.
#   packaging/test-install-chroot.sh [DEB_DIR] [WORK_DIR]     (defaults build/debs, build/chroot)
#   packaging/test-install-chroot.sh --bootstrap [WORK_DIR]   only makes the root, for a later
#                                                             run to use once (scripts/test.sh
#                                                             makes it while it builds)
#
# Why a debootstrap chroot: it is a minimal Debian 12 system that shares nothing with the build
# machine but the kernel, so apt must resolve every dependency the packages declare from the
# archive, and nothing the build left behind (headers, libraries, Python modules) can make a
# broken package look fine. A container image or a VM would need a registry or an image this
# machine cannot reach; for user-space packages the shared kernel changes nothing.
#
# In the root it: installs libmofb1, libmofb-dev, python3-mofb, mofb-tools and mofb-mpi with apt;
# compiles and runs examples/c/extract_custom_env.c through pkg-config and through CMake
# find_package(mofb); imports mofb with /usr/bin/python3 and runs a pretrain -> extract; runs the
# mofb and mofb-reproduce commands; purges the packages and checks that none of their files is
# left.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
bootstrap_only=0
if [ "${1:-}" = "--bootstrap" ]; then
  bootstrap_only=1
  work=${2:-$repo/build/chroot}
else
  debs=$(cd "${1:-$repo/build/debs}" && pwd)
  work=${2:-$repo/build/chroot}
fi
mirror=${MOFB_DEBIAN_MIRROR:-http://deb.debian.org/debian}
root=$work/root
[ "$(id -u)" -eq 0 ] || { echo "test-install-chroot: must run as root"; exit 1; }
command -v debootstrap > /dev/null || { echo "test-install-chroot: needs debootstrap"; exit 1; }
[ "$bootstrap_only" = 1 ] ||
  ls "$debs"/libmofb1_*.deb "$debs"/libmofb-dev_*.deb "$debs"/python3-mofb_*.deb \
     "$debs"/mofb-tools_*.deb "$debs"/mofb-mpi_*.deb > /dev/null

step() { echo; echo "== $*"; }
in_root() { chroot "$root" /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/root \
              LANG=C.UTF-8 DEBIAN_FRONTEND=noninteractive "$@"; }
cleanup() {
  for m in proc sys dev/pts; do mountpoint -q "$root/$m" && umount "$root/$m"; done
  true
}
trap cleanup EXIT

step "a fresh Debian 12 root (debootstrap --variant=minbase bookworm)"
if [ "$bootstrap_only" = 0 ] && [ -f "$work/bootstrapped" ]; then
  # Made by --bootstrap and not used since: this run takes it, and no other run will.
  rm "$work/bootstrapped"
  echo "debootstrap: made beforehand (--bootstrap: $(cat "$work/debootstrap.time")), $(du -sh "$root" | cut -f1)"
else
  rm -rf "$work"
  mkdir -p "$work"
  start=$(date +%s)
  debootstrap --variant=minbase bookworm "$root" "$mirror" > "$work/debootstrap.log" 2>&1 ||
    { tail -20 "$work/debootstrap.log"; exit 1; }
  echo "$(( $(date +%s) - start )) s" > "$work/debootstrap.time"
  echo "debootstrap: $(cat "$work/debootstrap.time"), $(du -sh "$root" | cut -f1)"
  if [ "$bootstrap_only" = 1 ]; then
    touch "$work/bootstrapped"
    exit 0
  fi
fi
cp /etc/resolv.conf "$root/etc/resolv.conf"
mount -t proc proc "$root/proc"
mount -t sysfs sysfs "$root/sys"  # OpenMPI's hwloc reads the CPU topology there
mount -t devpts devpts "$root/dev/pts"
in_root apt-get update -qq

step "installing the packages with apt (dependencies from the archive)"
mkdir -p "$root/tmp/debs"
cp "$debs"/libmofb1_*.deb "$debs"/libmofb-dev_*.deb "$debs"/python3-mofb_*.deb \
   "$debs"/mofb-tools_*.deb "$debs"/mofb-mpi_*.deb "$root/tmp/debs/"
in_root sh -c 'apt-get install -y -qq --no-install-recommends /tmp/debs/*.deb' > "$work/apt.log" 2>&1 ||
  { tail -30 "$work/apt.log"; exit 1; }
in_root dpkg-query -W -f='${Package} ${Version} ${Status}\n' libmofb1 libmofb-dev python3-mofb mofb-tools

step "compilers, pkg-config and CMake for the C and C++ examples (not dependencies of ours)"
in_root apt-get install -y -qq --no-install-recommends gcc g++ libc6-dev pkg-config cmake make \
  > "$work/apt-tools.log" 2>&1 || { tail -30 "$work/apt-tools.log"; exit 1; }
mkdir -p "$root/tmp/example"
cp "$repo/examples/c/extract_custom_env.c" "$repo/examples/cpp/extract_custom_env.cpp" "$root/tmp/example/"
cat > "$root/tmp/example/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.16)
project(extract_custom_env C)
find_package(mofb 1.0 REQUIRED)
message(STATUS "found mofb ${mofb_VERSION}")
add_executable(extract_custom_env extract_custom_env.c)
target_link_libraries(extract_custom_env PRIVATE mofb::mofb)
CMAKE

step "the C example through pkg-config"
in_root sh -c 'cd /tmp/example && echo "pkg-config: $(pkg-config --modversion mofb): $(pkg-config --cflags --libs mofb)" &&
  cc -std=c99 -Wall -Wextra -Werror extract_custom_env.c $(pkg-config --cflags --libs mofb) -o by-pkg-config &&
  ./by-pkg-config 3000'

step "the C++ example (<mofb.hpp>) through pkg-config"
in_root sh -c 'cd /tmp/example &&
  c++ -std=c++17 -Wall -Wextra -Werror extract_custom_env.cpp $(pkg-config --cflags --libs mofb) -o cpp-by-pkg-config &&
  ./cpp-by-pkg-config 3000 | grep "recovered"'

step "the C example through CMake find_package(mofb)"
in_root sh -c 'cd /tmp/example && cmake -S . -B build > cmake.log && grep "found mofb" cmake.log &&
  cmake --build build > /dev/null && ./build/extract_custom_env 3000 | tail -1'

step "Python: import mofb with /usr/bin/python3, pretrain and extract"
in_root /usr/bin/python3 -c '
import mofb
env = mofb.make("dst-convex")
agent = mofb.Agent(env, z_dim=16, f_hidden=32, b_hidden=32, encoding="scaled", params={"random_steps": 500})
agent.train(env, 2000)
r = mofb.extract(agent, mofb.make("dst-concave"), weights=11, pool_episodes=16, gaussians=256)
print("mofb", mofb.__version__, "from", mofb.__file__)
print(r)'

step "the mofb command"
in_root sh -c 'mofb version && mofb front dst-concave --gamma 0.99 | head -4 &&
  mofb pretrain --env dst-convex --steps 2000 --z-dim 16 --f-hidden 32 --b-hidden 32 --set random_steps=500 -o /tmp/a.mofb --quiet &&
  mofb extract --agent /tmp/a.mofb --env dst-convex --weights 11 --pool-episodes 8 --gaussians 64 --quiet | head -3 &&
  man -w mofb 2> /dev/null || test -f /usr/share/man/man1/mofb.1.gz'

step "the mofb-reproduce command, and the old mofb reproduce naming it"
in_root sh -c 'mofb-reproduce --version && mofb-reproduce discrete --help | grep -q -- --budget-curve &&
  mofb reproduce 2>&1 | grep "mofb-reproduce discrete" &&
  (man -w mofb-reproduce 2> /dev/null || test -f /usr/share/man/man1/mofb-reproduce.1.gz)'

step "the mofb-mpi command on 2 ranks (the same table as mofb extract)"
in_root sh -c 'mofb extract --agent /tmp/a.mofb --env dst-convex --weights 11 --pool-episodes 8 --gaussians 64 --quiet --print-json > /tmp/one.json &&
  mpirun --allow-run-as-root --oversubscribe -n 2 mofb-mpi extract --agent /tmp/a.mofb --env dst-convex --weights 11 --pool-episodes 8 --gaussians 64 --quiet --print-json > /tmp/two.json &&
  grep -v seconds /tmp/one.json > /tmp/one.txt && grep -v seconds /tmp/two.json > /tmp/two.txt &&
  cmp /tmp/one.txt /tmp/two.txt && echo "mofb-mpi on 2 ranks: the summary of one process" &&
  (man -w mofb-mpi 2> /dev/null || test -f /usr/share/man/man1/mofb-mpi.1.gz)'

step "the MuJoCo plugin: absent, libmofb has no MuJoCo; installed, its ids work; MuJoCo gone, a clear error"
in_root sh -c '! dpkg-query -W -f="\${Status}" libmujoco2.2.2 2>/dev/null | grep -q "install ok" &&
  echo "libmujoco2.2.2 is not installed with libmofb" &&
  ! mofb envs | grep -q mo-hopper-2d-v4'
cp "$debs"/mofb-plugin-mujoco_*.deb "$root/tmp/debs/"
in_root sh -c 'apt-get install -y -qq --no-install-recommends /tmp/debs/mofb-plugin-mujoco_*.deb' \
  > "$work/apt-mujoco.log" 2>&1 || { tail -30 "$work/apt-mujoco.log"; exit 1; }
in_root sh -c 'mofb envs | grep -E "^mo-(hopper-2d|halfcheetah)-v4" &&
  mofb pretrain --env mo-hopper-2d-v4 --steps 600 --z-dim 8 --f-hidden 32 --b-hidden 32 --actor-hidden 32 --set batch_size=32 --set random_steps=200 -o /tmp/h.mofb --quiet &&
  mofb info /tmp/h.mofb | grep -E "kind +continuous"'
in_root /usr/bin/python3 -c '
import mofb, numpy as np
env = mofb.make("mo-halfcheetah-v4")
env.reset(seed=0)
_, reward, _, _, _ = env.step(np.zeros(env.action_dim))
print("mo-halfcheetah-v4 from Python:", env, reward, env.outcome_features())'
in_root dpkg --force-depends -r libmujoco2.2.2 > /dev/null 2>&1
in_root sh -c 'mofb envs mo-hopper-2d-v4 2>&1 | tee /tmp/missing.txt; grep -q "libmofb-mujoco.so could not be loaded: libmujoco.so.2.2.2" /tmp/missing.txt' ||
  { echo "FAIL: no clear error without libmujoco"; exit 1; }
echo "without libmujoco: the error names the plugin and the missing library"

step "removing the packages"
files=$(in_root dpkg -L libmofb1 libmofb-dev python3-mofb mofb-tools mofb-mpi mofb-plugin-mujoco | sort -u)
in_root apt-get purge -y -qq libmofb1 libmofb-dev python3-mofb mofb-tools mofb-mpi mofb-plugin-mujoco > "$work/purge.log" 2>&1 ||
  { tail -20 "$work/purge.log"; exit 1; }
left=$(in_root dpkg-query -W -f='${Package} ${Status}\n' libmofb1 libmofb-dev python3-mofb mofb-tools mofb-mpi mofb-plugin-mujoco 2>/dev/null |
       grep -v "not-installed" || true)
[ -z "$left" ] || { echo "FAIL: still registered: $left"; exit 1; }
leftovers=0
while read -r f; do
  # Directories may be shared with other packages; every file must be gone.
  if { [ -e "$root$f" ] || [ -L "$root$f" ]; } && [ ! -d "$root$f" ]; then
    echo "left behind: $f"
    leftovers=$((leftovers + 1))
  fi
done <<< "$files"
for d in /usr/lib/python3/dist-packages/mofb /usr/include/mofb /usr/lib/x86_64-linux-gnu/cmake/mofb /usr/share/mofb; do
  [ ! -e "$root$d" ] || { echo "left behind: $d"; ls -la "$root$d"; leftovers=$((leftovers + 1)); }
done
[ "$leftovers" -eq 0 ] || { echo "FAIL: $leftovers paths left behind"; exit 1; }
echo "purged: no package registered, none of their $(wc -l <<< "$files") paths left"

cleanup
echo
echo "install test: OK"
