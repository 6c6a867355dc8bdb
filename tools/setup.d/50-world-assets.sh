#!/usr/bin/env bash
# cp-world assets: real pedestrian silhouettes for the renderer.
# 1. vtest.avi (a fixed camera over a plaza with people walking) from Debian's
#    opencv-doc: `apt-get download` the .deb, then extract only that file.
# 2. Cut silhouettes with masks out of it by background subtraction with the
#    project's own code (tools/world/pedestrian_sprites.cpp, compiled here with
#    g++ since setup runs before the CMake build) into $CPOBU_HOME/world/sprites.
# Idempotent: the sprites of one version of the extractor sources live in
# sprites.<hash>, and sprites is a symlink switched atomically to the current
# one, so trees with different extractor versions sharing one CPOBU_HOME never
# see a missing or half-written folder.
set -euo pipefail
W=$CPOBU_HOME/world
VIDEO=$W/vtest.avi
SPR=$W/sprites
SRC=$CPOBU_ROOT/tools/world
hash_now() { cat "$SRC/pedestrian_sprites.cpp" "$SRC/sprites.h" "$SRC/sprite_extract_main.cpp" | sha256sum | cut -c1-16; }
HASH=$(hash_now)
VERSIONED=$W/sprites.$HASH
# Points the sprites symlink at $VERSIONED by an atomic rename.
switch_link() {
  [ -L "$SPR" ] || rm -rf "$SPR"          # a plain folder from an older set-up
  ln -sfn "sprites.$HASH" "$SPR.new.$$" && mv -T "$SPR.new.$$" "$SPR" || die "cannot point $SPR at $VERSIONED"
}
if [ -s "$VIDEO" ] && [ -f "$VERSIONED/manifest.txt" ]; then
  [ "$(readlink "$SPR" 2>/dev/null)" = "sprites.$HASH" ] || { [ "$CHECK" = 1 ] || switch_link; }
  say "world: $(ls "$VERSIONED"/ped_*.png | wc -l) pedestrian sprites present ($SPR -> sprites.$HASH)"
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
EXTRACTOR=$W/bin/cp-world-sprites.$HASH
# shellcheck disable=SC2046
g++ -std=c++17 -O2 -o "$EXTRACTOR.$$" "$SRC/sprite_extract_main.cpp" "$SRC/pedestrian_sprites.cpp" \
  $(pkg-config --cflags --libs opencv4) || die "building cp-world-sprites failed"
mv -f "$EXTRACTOR.$$" "$EXTRACTOR"
tmp_spr=$W/sprites.tmp.$$
rm -rf "$tmp_spr"
"$EXTRACTOR" "$VIDEO" "$tmp_spr" >/dev/null || { rm -rf "$tmp_spr"; die "silhouette extraction from $VIDEO failed"; }
[ -f "$tmp_spr/manifest.txt" ] || die "the extractor wrote no manifest.txt"
rm -rf "$VERSIONED"
mv -T "$tmp_spr" "$VERSIONED" || die "cannot move the sprites into $VERSIONED"
switch_link
say "world: $(ls "$VERSIONED"/ped_*.png | wc -l) pedestrian sprites extracted into $VERSIONED ($SPR points there)"
