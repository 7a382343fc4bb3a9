#!/usr/bin/env bash
# Builds the Debian packages (libmofb1, libmofb-dev, python3-mofb, mofb-tools and their
# -dbgsym) from the tracked source files with dpkg-buildpackage -b -us -uc, then runs lintian.
#   packaging/build-debs.sh [OUT_DIR]        (default build/debs)
# DEB_BUILD_OPTIONS is passed through: "nocheck" skips the tests during the package build.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=$(mkdir -p "${1:-$root/build/debs}" && cd "${1:-$root/build/debs}" && pwd)
version=$(sed -n '1s/^mofb (\([^)]*\)).*/\1/p' "$root/packaging/debian/changelog")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The source tree as git tracks it (plus uncommitted changes), with debian/ at its root.
tree="$work/mofb-$version"
mkdir -p "$tree"
if git -C "$root" rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  git -C "$root" ls-files -z --cached --others --exclude-standard |
    (cd "$root" && xargs -0 tar -cf - --no-recursion) | tar -xf - -C "$tree"
else
  tar -C "$root" --exclude=./build --exclude='./build*' -cf - . | tar -xf - -C "$tree"
fi
rm -rf "$tree/debian"
cp -a "$root/packaging/debian" "$tree/debian"

# With ccache as CMake's compiler launcher (CMAKE_CXX_COMPILER_LAUNCHER=ccache, as
# scripts/test.sh sets it), paths under the tree are hashed relative to it, so a build of the
# same sources with the same flags elsewhere (scripts/test.sh's build stage) gives cache hits.
export CCACHE_BASEDIR=$tree
echo "build-debs: dpkg-buildpackage in $tree (DEB_BUILD_OPTIONS=${DEB_BUILD_OPTIONS:-})"
(cd "$tree" && dpkg-buildpackage -b -us -uc -j"$(nproc)") > "$work/build.log" 2>&1 ||
  { tail -60 "$work/build.log"; echo "build-debs: dpkg-buildpackage failed"; exit 1; }
cp "$work/build.log" "$out/dpkg-buildpackage.log"
rm -f "$out"/*.deb "$out"/*.ddeb "$out"/*.changes "$out"/*.buildinfo
mv "$work"/*.deb "$work"/*.changes "$work"/*.buildinfo "$out"/
mv "$work"/*.ddeb "$out"/ 2> /dev/null || true

echo "build-debs: packages in $out"
ls -l "$out"/*.deb | awk '{ printf "  %-60s %9d bytes\n", $9, $5 }' | sed "s|$out/||"
changes=$(ls "$out"/*.changes)
echo "build-debs: lintian $(basename "$changes")"
lintian --info --display-info --pedantic "$changes" | tee "$out/lintian.txt" || true
if grep -q '^E:' "$out/lintian.txt"; then
  echo "build-debs: lintian reports errors"
  exit 1
fi
echo "build-debs: lintian reports no errors"
