#!/bin/sh
# netns.sh CMD [ARG...]: run CMD in a private network namespace that has only
# loopback, up, with multicast (224.0.0.0/4) routed to it. LCM's default UDP
# multicast and DDS discovery then never leave the host. Every live test and
# the demo go through here. Exit status is CMD's.
set -u
usage() { echo "usage: tools/netns.sh CMD [ARG...]" >&2; exit 2; }
[ $# -ge 1 ] || usage
case "$1" in -h|--help) echo "usage: tools/netns.sh CMD [ARG...]  (runs CMD in a loopback-only network namespace)"; exit 0;; -*) echo "netns.sh: unknown option '$1'" >&2; exit 2;; esac

# Already inside one of ours: run directly (nested scripts share the bus).
if [ "${CPOBU_NETNS:-}" = 1 ]; then exec "$@"; fi

command -v unshare >/dev/null 2>&1 || { echo "netns.sh: 'unshare' not found (apt-get install util-linux)" >&2; exit 3; }
command -v ip >/dev/null 2>&1 || { echo "netns.sh: 'ip' not found (apt-get install iproute2)" >&2; exit 3; }
if ! unshare --net true 2>/dev/null; then
  echo "netns.sh: cannot create a network namespace here (needs root or CAP_SYS_ADMIN, and a kernel with user/net namespaces); refusing to run LCM multicast on the host network" >&2
  exit 3
fi
export CPOBU_NETNS=1
exec unshare --net sh -c '
  ip link set lo up || { echo "netns.sh: cannot bring lo up" >&2; exit 3; }
  ip link set lo multicast on 2>/dev/null || true
  ip route add 224.0.0.0/4 dev lo || { echo "netns.sh: cannot route multicast to lo" >&2; exit 3; }
  exec "$@"' sh "$@"
