#!/usr/bin/env bash
# Regenerates docs/figures/explorer-*.png, one screenshot per kind of front explorer page, by
# running the browser test that draws them (tests/browser/test_explorer.py) in headless
# Chromium. Needs a build (scripts/build.sh) and scripts/setup-debian.sh's browser packages.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
shots="$build/explorer-screenshots"
rm -rf "$shots"
PYTHONPATH="$build/python" MOFB_CLI="$build/tools/mofb/mofb" MOFB_SCREENSHOT_DIR="$shots" \
  /usr/bin/python3 -m pytest -q -p no:cacheprovider "$root/tests/browser/test_explorer.py" \
  -k page_kind
cp "$shots"/explorer-*.png "$root/docs/figures/"
ls -l "$root"/docs/figures/explorer-*.png
