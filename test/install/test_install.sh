#!/usr/bin/env bash
# Install test: `cmake --install` into a scratch prefix, then, with the source
# and build trees hidden (an empty folder bind-mounted over each in a private
# mount namespace), the installed daemons and tools run on sample inputs and
# the example consumer (examples/select_consumer) builds against the installed
# CMake package and, separately, against pkg-config, and solves the same
# instance as the installed cp-select. Needs CPOBU_SOURCE_DIR, CPOBU_BUILD_DIR
# and root (unshare -m).
set -u
SRC=${CPOBU_SOURCE_DIR:?}
BUILD=${CPOBU_BUILD_DIR:?}
T=$(mktemp -d /tmp/cpobu-install.XXXXXX)
trap 'rm -rf "$T"' EXIT
P=$T/prefix
fails=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fails=$((fails + 1)); }

cmake --install "$BUILD" --prefix "$P" >"$T/install.log" 2>&1 || { cat "$T/install.log"; echo "FAIL cmake --install"; exit 1; }
ok "cmake --install --prefix $P ($(wc -l <"$BUILD/install_manifest.txt") files)"

# What the issue lists must be there.
for f in bin/cp-obu bin/cp-chemu bin/cp-select bin/cp-detect bin/cp-world bin/cp-eval \
         bin/cp-dds-bridge bin/cpobu-setup-assets bin/cpobu-lcm-echo \
         etc/cpobu/cp-obu.conf etc/cpobu/cp-chemu.conf etc/cpobu/cp-detect.conf \
         include/cpobu/select.h include/cpobu/cp_err.h include/cpobu/cp_beacon_t.h \
         lib/libcp_select.a lib/libcp_common.a lib/libcp_lcmtypes.a \
         lib/cmake/cpobu/cpobuConfig.cmake lib/cmake/cpobu/cpobuTargets.cmake \
         lib/pkgconfig/cpobu-select.pc lib/pkgconfig/cpobu-runtime.pc \
         share/cpobu/python/cp/__init__.py share/java/cpobu-types.jar \
         share/cpobu/scenarios/demo_foggy_n10.json share/cpobu/setup/tools/setup.d/40-models.sh \
         'lib/systemd/system/cpobu-obu@.service' lib/systemd/system/cpobu-chemu.service \
         lib/systemd/system/cpobu-detect.service lib/systemd/system/cpobu-world.service \
         lib/systemd/system/cpobu.target; do
  [ -e "$P/$f" ] || bad "missing $f"
done
# Units name the installed binaries and configuration, not the build tree.
grep -q "^ExecStart=$P/bin/cp-obu --config $P/etc/cpobu/cp-obu.conf --id %i" "$P/lib/systemd/system/cpobu-obu@.service" \
  && ok "cpobu-obu@.service runs $P/bin/cp-obu with $P/etc/cpobu/cp-obu.conf" \
  || bad "cpobu-obu@.service ExecStart: $(grep ExecStart "$P/lib/systemd/system/cpobu-obu@.service")"
if grep -rlF -e "$SRC" -e "$BUILD" "$P/etc" "$P/lib/systemd" "$P/lib/pkgconfig" "$P/lib/cmake" "$P/bin/cpobu-setup-assets" >"$T/refs"; then
  bad "installed text files name the source or build tree: $(tr '\n' ' ' <"$T/refs")"
else
  ok "no installed text file names the source or build tree"
fi

# Inputs, and the example's sources, copied out before the trees are hidden.
veh() { printf '{"id": %s, "x": %s, "lane": %s, "speed_mps": 10, "beta": %s, "mean_delay_ms": 20, "demand_bits": 80000}' "$@"; }
printf '{"M": 2, "vehicles": [%s, %s, %s, %s, %s]}' "$(veh 1 10 0 0.1)" "$(veh 2 35 1 0.3)" \
  "$(veh 3 60 0 0.05)" "$(veh 4 90 2 0.2)" "$(veh 5 120 1 0.4)" >"$T/instance.json"
cp -r "$SRC/examples/select_consumer" "$T/example"
mkdir -p "$T/empty"

cat >"$T/inside.sh" <<'EOF'
#!/usr/bin/env bash
# Runs with the source and build trees hidden.
set -u
T=$1 P=$2 SRC=$3 BUILD=$4
fails=0
ok() { echo "ok   $*"; }
bad() { echo "FAIL $*"; fails=$((fails + 1)); }
[ -z "$(ls -A "$SRC")" ] && { [ ! -e "$BUILD" ] || [ -z "$(ls -A "$BUILD")" ]; } \
  && ok "source and build trees hidden" || bad "trees still visible"
export PATH=$P/bin:/usr/bin:/bin

# The installed selector on a sample instance.
if cp-select --instance "$T/instance.json" --algo exact >"$T/select.json" 2>"$T/select.err"; then
  sel=$(python3 -c 'import json,sys; print(" ".join(map(str, json.load(open(sys.argv[1]))["selected"])))' "$T/select.json")
  [ -n "$sel" ] && ok "installed cp-select --algo exact selects [$sel]" || bad "cp-select chose nothing: $(cat "$T/select.json")"
else
  bad "installed cp-select: $(cat "$T/select.err")"; sel=""
fi

# The installed sidelink simulator, a short offline run.
SIM=(cp-slsim)
if "${SIM[@]}" --road-m 1500 --density 0.05 --duration-s 1 --warmup-s 0.5 --seed 3 --csv "$T/sim.csv" >"$T/sim.out" 2>&1 \
   && [ "$(head -1 "$T/sim.csv")" = "distance_m,pdr,p_hd,p_sen,p_pro,p_col" ] && [ "$(wc -l <"$T/sim.csv")" -gt 5 ]; then
  ok "installed ${SIM[*]}: $(($(wc -l <"$T/sim.csv") - 1)) distance rows"
else
  bad "installed ${SIM[*]}: $(tail -3 "$T/sim.out")"
fi

# The installed daemons read their installed configuration.
out=$(cp-obu --config "$P/etc/cpobu/cp-obu.conf" --id 1 --role helper --print-config 2>&1) \
  && printf '%s\n' "$out" | grep -Eq '^cycle_ms *= *1000' \
  && ok "cp-obu reads $P/etc/cpobu/cp-obu.conf" || bad "cp-obu --config: $out"
out=$(cp-chemu --config "$P/etc/cpobu/cp-chemu.conf" --print-config 2>&1) \
  && printf '%s\n' "$out" | grep -Eq '^bg_density *= *0.1' \
  && ok "cp-chemu reads $P/etc/cpobu/cp-chemu.conf" || bad "cp-chemu --config: $out"
cp-detect --help >/dev/null 2>&1 && ok "cp-detect --help" || bad "cp-detect --help"
cp-world --help >/dev/null 2>&1 && ok "cp-world --help" || bad "cp-world --help"

# The example consumer through find_package(cpobu).
if cmake -S "$T/example" -B "$T/example-build" -G Ninja -DCMAKE_PREFIX_PATH="$P" >"$T/ex.log" 2>&1 \
   && cmake --build "$T/example-build" >>"$T/ex.log" 2>&1; then
  ok "examples/select_consumer builds against find_package(cpobu)"
  exout=$("$T/example-build/select_consumer" "$T/instance.json" 2>&1)
  exsel=$(printf '%s\n' "$exout" | sed -n 's/^exact: F=[^ ]* helpers//p' | sed 's/:[0-9]*//g; s/^ //')
  [ -n "$sel" ] && [ "$exsel" = "$sel" ] && ok "select_consumer's exact choice [$exsel] equals cp-select's" \
    || bad "select_consumer: '$exout' vs cp-select [$sel]"
else
  bad "example build: $(tail -20 "$T/ex.log")"
fi
# ... and through pkg-config, by hand.
if flags=$(PKG_CONFIG_PATH=$P/lib/pkgconfig pkg-config --cflags --libs cpobu-select-json) \
   && cc -o "$T/consumer-pc" "$T/example/main.c" $flags >"$T/pc.log" 2>&1; then
  pcsel=$("$T/consumer-pc" "$T/instance.json" | sed -n 's/^exact: F=[^ ]* helpers//p' | sed 's/:[0-9]*//g; s/^ //')
  [ "$pcsel" = "$sel" ] && ok "pkg-config cpobu-select build gives the same choice" || bad "pkg-config build chose [$pcsel]"
else
  bad "pkg-config build: ${flags:-no flags} $(cat "$T/pc.log")"
fi
exit $fails
EOF
chmod +x "$T/inside.sh"
# The build tree first: it is often inside the source tree, which hides it.
unshare -m sh -c "mount --bind '$T/empty' '$BUILD' && mount --bind '$T/empty' '$SRC' && exec '$T/inside.sh' '$T' '$P' '$SRC' '$BUILD'"
rc=$?
[ "$rc" -eq 0 ] || { echo "FAIL inside the hidden-tree namespace: $rc check(s) failed"; fails=$((fails + 1)); }

if [ "$fails" -ne 0 ]; then echo "test_install: $fails failure(s)"; exit 1; fi
echo "test_install: all checks passed"
