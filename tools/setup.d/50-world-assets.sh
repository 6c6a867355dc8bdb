#!/usr/bin/env bash
# cp-world assets: real pedestrian silhouettes for the renderer.
# 1. vtest.avi (a fixed camera over a plaza with people walking) from Debian's
#    opencv-doc: `apt-get download` the .deb, then extract only that file.
# 2. Cut silhouettes with masks out of it by background subtraction with the
#    project's own code (tools/world/pedestrian_sprites.cpp, compiled here with
#    g++ since setup runs before the CMake build) into $CPOBU_HOME/world/sprites.
# Idempotent: a stamp holds the hash of the extractor sources; nothing is redone
# while the sprites and the stamp match.
set -euo pipefail
W=$CPOBU_HOME/world
VIDEO=$W/vtest.avi
SPR=$W/sprites
SRC=$CPOBU_ROOT/tools/world
STAMP=$SPR/.cpobu-extractor
hash_now() { cat "$SRC/pedestrian_sprites.cpp" "$SRC/sprites.h" "$SRC/sprite_extract_main.cpp" | sha256sum | cut -d' ' -f1; }
HASH=$(hash_now)
if [ -s "$VIDEO" ] && [ -f "$SPR/manifest.txt" ] && [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$HASH" ]; then
  say "world: $(ls "$SPR"/ped_*.png | wc -l) pedestrian sprites present ($SPR)"
  exit 0
fi
if [ "$CHECK" = 1 ]; then echo "setup: world assets missing or stale: $SPR"; exit 1; fi
mkdir -p "$W"
if [ ! -s "$VIDEO" ]; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  say "world: fetching opencv-doc for vtest.avi"
  (cd "$tmp" && apt-get download opencv-doc >/dev/null 2>&1) || {
    apt-get update -qq || die "apt-get update failed"
    (cd "$tmp" && apt-get download opencv-doc >/dev/null 2>&1) || die "apt-get download opencv-doc failed"
  }
  deb=$(ls "$tmp"/opencv-doc_*.deb 2>/dev/null | head -1)
  [ -n "$deb" ] || die "opencv-doc .deb not downloaded"
  dpkg-deb --fsys-tarfile "$deb" | tar -x -C "$tmp" ./usr/share/doc/opencv-doc/examples/data/vtest.avi \
    || die "vtest.avi not found in $deb"
  mv "$tmp/usr/share/doc/opencv-doc/examples/data/vtest.avi" "$VIDEO"
fi
command -v g++ >/dev/null || die "g++ missing (10-debian.sh installs build-essential)"
pkg-config --exists opencv4 || die "opencv4 missing (apt-get install libopencv-dev)"
mkdir -p "$W/bin"
say "world: building the silhouette extractor"
# shellcheck disable=SC2046
g++ -std=c++17 -O2 -o "$W/bin/cp-world-sprites" "$SRC/sprite_extract_main.cpp" "$SRC/pedestrian_sprites.cpp" \
  $(pkg-config --cflags --libs opencv4) || die "building cp-world-sprites failed"
rm -rf "$SPR"
"$W/bin/cp-world-sprites" "$VIDEO" "$SPR" >/dev/null || die "silhouette extraction from $VIDEO failed"
echo "$HASH" > "$STAMP"
say "world: $(ls "$SPR"/ped_*.png | wc -l) pedestrian sprites extracted into $SPR"
