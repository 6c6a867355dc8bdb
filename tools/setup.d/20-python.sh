#!/usr/bin/env bash
# Python venv for the tools (lcm-echo, plots, experiment drivers), outside git
# in $CPOBU_HOME/venv, from PyPI with pinned versions. Debian's python3 is used
# so the venv does not depend on a user's pyenv.
set -euo pipefail
VENV=$CPOBU_HOME/venv
REQ=$CPOBU_ROOT/tools/requirements.txt
STAMP=$VENV/.cpobu-requirements
if [ -x "$VENV/bin/python" ] && [ -f "$STAMP" ] && cmp -s "$REQ" "$STAMP"; then
  say "python: venv up to date ($VENV)"
  exit 0
fi
if [ "$CHECK" = 1 ]; then echo "setup: python venv missing or stale: $VENV"; exit 1; fi
PY=/usr/bin/python3
[ -x "$PY" ] || die "/usr/bin/python3 missing (apt-get install python3)"
[ -x "$VENV/bin/python" ] || { say "python: creating venv $VENV"; "$PY" -m venv "$VENV" || die "python3 -m venv failed (apt-get install python3-venv)"; }
say "python: installing $(grep -cv '^#' "$REQ") pinned packages"
"$VENV/bin/pip" install -q --disable-pip-version-check -r "$REQ" || die "pip install -r $REQ failed"
cp "$REQ" "$STAMP"
say "python: venv ready"
