#!/usr/bin/env bash
# Independent DDS client for the bridge tests (tools/dds_bridge): the PyPI
# Cyclone DDS Python binding, the same 0.10.2 as Debian's libddsc, built
# against the system library into its own venv $CPOBU_HOME/venv-dds. Its
# `cyclonedds` CLI and its idlc Python backend read the bridge's topics with
# the IDL alone (no project code). Idempotent: checks first, installs only
# what is missing, honours $CHECK.
#
# cyclonedds 0.10.2 is an sdist; its build helper looks for
# $CYCLONEDDS_HOME/{include,bin,lib/libddsc.so}, while Debian keeps the
# library under lib/x86_64-linux-gnu, hence the symlink shim
# (tools/dds_bridge/README.md).
set -euo pipefail
VERSION=0.10.2
VENV=$CPOBU_HOME/venv-dds
SHIM=$CPOBU_HOME/cyclonedds-home
STAMP=$VENV/.cpobu-cyclonedds-$VERSION
if [ -x "$VENV/bin/python" ] && [ -f "$STAMP" ] && "$VENV/bin/python" -c 'import cyclonedds.domain' 2>/dev/null; then
  say "dds: python cyclonedds $VERSION present ($VENV)"
  exit 0
fi
if [ "$CHECK" = 1 ]; then echo "setup: DDS client venv missing or stale: $VENV"; exit 1; fi
PY=/usr/bin/python3
[ -x "$PY" ] || die "/usr/bin/python3 missing (apt-get install python3)"
MULTIARCH=$(gcc -print-multiarch 2>/dev/null || true)
LIBDIR=/usr/lib/${MULTIARCH:-x86_64-linux-gnu}
[ -e "$LIBDIR/libddsc.so" ] || die "$LIBDIR/libddsc.so missing (apt-get install cyclonedds-dev)"
[ -x /usr/bin/idlc ] || die "/usr/bin/idlc missing (apt-get install cyclonedds-tools)"
mkdir -p "$SHIM"
ln -sfn /usr/include "$SHIM/include"
ln -sfn /usr/bin "$SHIM/bin"
ln -sfn "$LIBDIR" "$SHIM/lib"
[ -x "$VENV/bin/python" ] || { say "dds: creating venv $VENV"; "$PY" -m venv "$VENV" || die "python3 -m venv failed (apt-get install python3-venv)"; }
say "dds: building cyclonedds==$VERSION against $LIBDIR/libddsc.so"
CYCLONEDDS_HOME=$SHIM "$VENV/bin/pip" install -q --disable-pip-version-check "cyclonedds==$VERSION" \
  || die "pip install cyclonedds==$VERSION failed (needs python3-dev and cyclonedds-dev)"
"$VENV/bin/python" -c 'import cyclonedds.domain' || die "cyclonedds $VERSION does not import"
touch "$STAMP"
say "dds: python cyclonedds $VERSION ready"
