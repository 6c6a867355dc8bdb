#!/usr/bin/env bash
# Debian package test: cpack -G DEB from the build tree; the package's
# dependencies name the Debian runtime libraries the binaries link; dpkg -i
# installs it on this machine; the installed /usr/bin/cp-select and the
# sidelink simulator run on sample inputs and the units pass
# systemd-analyze verify; dpkg -r removes every file but the conffiles in
# /etc/cpobu, and dpkg -P those too. Needs root and CPOBU_BUILD_DIR.
set -u
BUILD=${CPOBU_BUILD_DIR:?}
[ "$(id -u)" = 0 ] || { echo "test_deb: needs root (dpkg -i)"; exit 1; }
if dpkg-query -W -f='${Status}' cpobu 2>/dev/null | grep -q installed; then
  echo "test_deb: a cpobu package is installed already; refusing to replace it"; exit 1
fi
T=$(mktemp -d /tmp/cpobu-deb.XXXXXX)
cleanup() { dpkg -P cpobu >/dev/null 2>&1; rm -rf "$T"; }
trap cleanup EXIT
fails=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fails=$((fails + 1)); }

(cd "$T" && cpack --config "$BUILD/CPackConfig.cmake" -G DEB -B "$T/pkg") >"$T/cpack.log" 2>&1 \
  || { tail -30 "$T/cpack.log"; echo "FAIL cpack"; exit 1; }
deb=$(ls "$T"/pkg/cpobu_*.deb 2>/dev/null | head -1)
[ -n "$deb" ] || { tail -30 "$T/cpack.log"; echo "FAIL no .deb written"; exit 1; }
ok "cpack wrote $(basename "$deb") ($(du -k "$deb" | cut -f1) kB)"

depends=$(dpkg-deb -f "$deb" Depends)
for lib in liblcm1 libturbojpeg0 libssl3 libopencv-dnn406 libcjson1 python3; do
  printf '%s' "$depends" | grep -q "\b$lib\b" || bad "Depends lacks $lib: $depends"
done
ok "Depends: $depends"
dpkg-deb -c "$deb" | grep -q ' ./usr/lib/systemd/system/cpobu-obu@.service$' && ok "units under /usr/lib/systemd/system" \
  || bad "no cpobu-obu@.service under /usr/lib/systemd/system"
dpkg-deb --ctrl-tarfile "$deb" | tar -xO ./conffiles >"$T/conffiles" 2>/dev/null
grep -qx /etc/cpobu/cp-obu.conf "$T/conffiles" && ok "conffiles: $(tr '\n' ' ' <"$T/conffiles")" \
  || bad "cp-obu.conf is not a conffile"

dpkg -i "$deb" >"$T/dpkg-i.log" 2>&1 || { cat "$T/dpkg-i.log"; echo "FAIL dpkg -i"; exit 1; }
ok "dpkg -i"
dpkg -L cpobu | while read -r f; do [ -f "$f" ] && echo "$f"; done >"$T/files"
ok "$(wc -l <"$T/files") files installed"

printf '{"M": 1, "vehicles": [{"id": 1, "x": 10}, {"id": 2, "x": 40}]}' >"$T/instance.json"
if out=$(/usr/bin/cp-select --instance "$T/instance.json" --algo exact 2>&1) && printf '%s' "$out" | grep -q '"selected": \[[12]\]'; then
  ok "/usr/bin/cp-select: $(printf '%s' "$out" | cut -c1-80)..."
else
  bad "/usr/bin/cp-select: $out"
fi
SIM=(/usr/bin/cp-slsim)
if "${SIM[@]}" --road-m 1500 --density 0.05 --duration-s 1 --warmup-s 0.5 --seed 3 --csv "$T/sim.csv" >"$T/sim.log" 2>&1 \
   && [ "$(wc -l <"$T/sim.csv")" -gt 5 ]; then
  ok "${SIM[*]}: $(($(wc -l <"$T/sim.csv") - 1)) rows"
else
  bad "${SIM[*]}: $(tail -3 "$T/sim.log")"
fi
/usr/bin/cp-obu --config /etc/cpobu/cp-obu.conf --id 3 --role helper --print-config >/dev/null 2>"$T/obu.err" \
  && ok "/usr/bin/cp-obu reads /etc/cpobu/cp-obu.conf" || bad "cp-obu --config /etc/cpobu/cp-obu.conf: $(cat "$T/obu.err")"
if systemd-analyze verify /usr/lib/systemd/system/cpobu-chemu.service /usr/lib/systemd/system/cpobu-detect.service \
     /usr/lib/systemd/system/cpobu-world.service /usr/lib/systemd/system/cpobu-obu@1.service \
     /usr/lib/systemd/system/cpobu.target >"$T/verify.log" 2>&1; then
  ok "systemd-analyze verify of the installed units"
else
  bad "systemd-analyze verify: $(cat "$T/verify.log")"
fi

dpkg -r cpobu >"$T/dpkg-r.log" 2>&1 || bad "dpkg -r: $(cat "$T/dpkg-r.log")"
left=$(while read -r f; do [ -e "$f" ] && ! grep -qx "$f" "$T/conffiles" && echo "$f"; done <"$T/files")
[ -z "$left" ] && ok "dpkg -r removed every file but the conffiles" || bad "left after dpkg -r: $left"
dpkg -P cpobu >"$T/dpkg-P.log" 2>&1 || bad "dpkg -P: $(cat "$T/dpkg-P.log")"
left=$(while read -r f; do [ -e "$f" ] && echo "$f"; done <"$T/files")
[ -z "$left" ] && [ ! -e /etc/cpobu ] && ok "dpkg -P removed the conffiles and /etc/cpobu" || bad "left after dpkg -P: $left"

if [ "$fails" -ne 0 ]; then echo "test_deb: $fails failure(s)"; exit 1; fi
echo "test_deb: all checks passed"
