#!/usr/bin/env bash
# sec_keys.sh: make the project CA and every vehicle's key pair and
# certificate for a scenario (obu/sec, docs/security.md), with cp-sec-tool.
# Keys never go into git: the default folder is
# $CPOBU_HOME/sec/<scenario name> (~/.cache/cpobu/sec/...). Prints the folder.
# An existing folder whose CA and certificates are all present is kept
# (--force makes everything anew).
#
# usage: tools/sec_keys.sh (--scenario FILE | --ids "0 1 2 ...") [--out DIR] [--days N] [--force]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=${CPOBU_BUILD_DIR:-$ROOT/build}/bin
SCENARIO="" IDS="" OUT="" DAYS=30 FORCE=0
die() { echo "sec_keys.sh: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --scenario) SCENARIO=${2:-}; shift 2 ;;
    --ids) IDS=${2:-}; shift 2 ;;
    --out) OUT=${2:-}; shift 2 ;;
    --days) DAYS=${2:-}; shift 2 ;;
    --force) FORCE=1; shift ;;
    -h|--help) sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[ -x "$BIN/cp-sec-tool" ] || die "$BIN/cp-sec-tool missing: build first"
[[ "$DAYS" =~ ^[0-9]+$ ]] && [ "$DAYS" -ge 1 ] || die "--days must be a whole number >= 1"
if [ -n "$SCENARIO" ]; then
  [ -f "$SCENARIO" ] || die "no such scenario file: $SCENARIO"
  PY=${CPOBU_HOME:-$HOME/.cache/cpobu}/venv/bin/python
  [ -x "$PY" ] || PY=python3
  IDS=$("$PY" -c 'import json,sys; print(" ".join(str(int(v["id"])) for v in json.load(open(sys.argv[1])).get("vehicles",[])))' "$SCENARIO") \
    || die "cannot read vehicle ids from $SCENARIO"
  NAME=$(basename "$SCENARIO" .json)
else
  NAME=ids
fi
[ -n "$IDS" ] || die "no vehicle ids (--scenario or --ids)"
for id in $IDS; do [[ "$id" =~ ^[0-9]+$ ]] || die "vehicle id '$id' is not a whole number"; done
[ -n "$OUT" ] || OUT=${CPOBU_HOME:-$HOME/.cache/cpobu}/sec/$NAME
mkdir -p "$OUT" && chmod 700 "$OUT"

complete=1
[ -f "$OUT/ca.cert" ] && [ -f "$OUT/ca.key.pem" ] || complete=0
for id in $IDS; do [ -f "$OUT/$id.cert" ] && [ -f "$OUT/$id.key.pem" ] || complete=0; done
# Certificates expire: remake the set when the CA has less than a day left.
if [ $complete = 1 ] && [ $FORCE = 0 ]; then
  until=$("$BIN/cp-sec-tool" show "$OUT/ca.cert" | sed -n 's/.* valid [0-9]*\.\.\([0-9]*\) .*/\1/p')
  [ -n "$until" ] && [ "$until" -gt $(( $(date +%s) + 86400 )) ] && { echo "$OUT"; exit 0; }
fi
"$BIN/cp-sec-tool" keygen "$OUT/ca.key.pem"
"$BIN/cp-sec-tool" ca --key "$OUT/ca.key.pem" --out "$OUT/ca.cert" --days "$DAYS"
for id in $IDS; do
  "$BIN/cp-sec-tool" keygen "$OUT/$id.key.pem"
  "$BIN/cp-sec-tool" issue --ca-key "$OUT/ca.key.pem" --ca-cert "$OUT/ca.cert" --key "$OUT/$id.key.pem" \
    --subject "$id" --out "$OUT/$id.cert" --days "$DAYS"
done
echo "$OUT"
