#!/usr/bin/env bash
# The gallery checked as a person would see it: build a gallery, open it in
# headless Chromium and take a screenshot. Not part of the required CI (it needs
# Debian's `chromium` package); see docs/drawings.md.
#
#   bash docs/gallery-screenshot.sh [OUT_DIR]
#
# Writes OUT_DIR/gallery/index.html (Example 4.18's 98 configurations),
# OUT_DIR/gallery.png (the screenshot), OUT_DIR/robot.png and OUT_DIR/robot.svg,
# and fails when Chromium cannot render the page or the screenshot is blank.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-target/gallery-check}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
if ! command -v chromium >/dev/null; then
  echo "chromium is not installed: apt-get update && apt-get install -y chromium" >&2
  exit 2
fi
cargo run -q -p modrob -- enumerate --links L,L,L --joints R,R,R --base FB \
  --topology serial --rule different-ends --gallery "$out/gallery"
printf '1 0 0 FB\n1 6 0 L\n0 1 8 L\n0 0 4 L\nR R R 0\n' > "$out/arm.aim"
cargo run -q -p modrob -- draw --aim "$out/arm.aim" --angles 0,-0.5236,0 --labels -o "$out/robot.svg"
cargo run -q -p modrob -- draw --aim "$out/arm.aim" --angles 0,-0.5236,0 --labels -o "$out/robot.png"
profile="$(mktemp -d)"
trap 'rm -rf "$profile"' EXIT
chromium --headless --no-sandbox --disable-gpu --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --user-data-dir="$profile" --hide-scrollbars \
  --screenshot="$out/gallery.png" --window-size=1280,1600 \
  "file://$out/gallery/index.html" 2>"$out/chromium.log" || {
  cat "$out/chromium.log" >&2
  exit 1
}
test -s "$out/gallery.png" || { echo "no screenshot written" >&2; exit 1; }
# A blank page compresses to almost nothing; 98 drawn robots do not.
size=$(stat -c %s "$out/gallery.png")
if [ "$size" -lt 50000 ]; then
  echo "the screenshot is $size bytes: the page looks blank" >&2
  exit 1
fi
echo "screenshot: $out/gallery.png ($size bytes); open it to look at the gallery"
