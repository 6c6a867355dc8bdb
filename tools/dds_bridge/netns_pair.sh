# netns_pair.sh: sourced by test/dds/two_hosts.sh and tools/bench/dds.sh. Two network
# namespaces ("hosts") joined by a veth pair, 10.231.0.1/24 and .2, each with
# lo up and multicast routed to lo, so LCM udpm stays on each host's
# loopback while Cyclone DDS talks unicast over the veth only (no multicast,
# peers listed). Names carry the caller's pid so
# parallel runs do not collide; pair_down always cleans up.
#
#   pair_up WORKDIR      creates $NSA/$NSB, writes $WORKDIR/cyclone-{a,b}.xml
#   in_a CMD... / in_b CMD...   run CMD in host A / B (DDS config exported)
#   pair_down            deletes both namespaces (idempotent)
PAIR_ID=cpb$$
NSA=${PAIR_ID}a NSB=${PAIR_ID}b
VETHA=${PAIR_ID}x VETHB=${PAIR_ID}y
ADDR_A=10.231.0.1 ADDR_B=10.231.0.2

pair_refuse() { echo "$0: $*; refusing to run (the test needs two private network namespaces: run as root with iproute2)" >&2; exit 3; }

cyclone_xml() { # IFACE FILE
  cat > "$2" <<XML
<?xml version="1.0" encoding="UTF-8" ?>
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces><NetworkInterface name="$1" /></Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>9</MaxAutoParticipantIndex>
      <Peers><Peer address="$ADDR_A" /><Peer address="$ADDR_B" /></Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
XML
}

pair_up() {
  PAIR_DIR=$1
  command -v ip >/dev/null 2>&1 || pair_refuse "'ip' not found (apt-get install iproute2)"
  ip netns add "$NSA" 2>/dev/null || pair_refuse "cannot create network namespace $NSA (ip netns add)"
  ip netns add "$NSB" 2>/dev/null || { pair_down; pair_refuse "cannot create network namespace $NSB"; }
  ip link add "$VETHA" netns "$NSA" type veth peer name "$VETHB" netns "$NSB" 2>/dev/null \
    || { pair_down; pair_refuse "cannot create the veth pair"; }
  for side in "$NSA $VETHA $ADDR_A" "$NSB $VETHB $ADDR_B"; do
    set -- $side
    ip -n "$1" link set lo up && ip -n "$1" route add 224.0.0.0/4 dev lo \
      && ip -n "$1" addr add "$3/24" dev "$2" && ip -n "$1" link set "$2" up \
      || { pair_down; pair_refuse "cannot configure $1"; }
  done
  cyclone_xml "$VETHA" "$PAIR_DIR/cyclone-a.xml"
  cyclone_xml "$VETHB" "$PAIR_DIR/cyclone-b.xml"
}

in_a() { ip netns exec "$NSA" env CPOBU_NETNS=1 CYCLONEDDS_URI="file://$PAIR_DIR/cyclone-a.xml" "$@"; }
in_b() { ip netns exec "$NSB" env CPOBU_NETNS=1 CYCLONEDDS_URI="file://$PAIR_DIR/cyclone-b.xml" "$@"; }

pair_down() {
  ip netns del "$NSA" 2>/dev/null || true
  ip netns del "$NSB" 2>/dev/null || true
}
