#!/usr/bin/env bash
# dds_security.sh: credentials for running cp-dds-bridge with DDS Security
# (authentication, access control, encryption) on Debian's Cyclone DDS 0.10.2,
# whose plugins ship in /usr/lib/x86_64-linux-gnu/libddsc0debian/
# (docs/security.md, "DDS"). Makes, in OUT:
#   identity_ca.pem / permissions_ca.pem (+ keys)   the two CAs (ECDSA P-256)
#   <host>.pem, <host>.key                           each host's identity
#   governance.p7s                                    config/security/governance.xml, signed
#   <host>.permissions.p7s                            what <host> may publish and subscribe
#   <host>.xml                                        the Cyclone <Security> section for <host>
# A host's permissions come from --allow HOST:PUB:SUB (topic patterns,
# comma-separated; default rt/cpobu/* both ways). Use a host's file together
# with the network config: CYCLONEDDS_URI="file://NET.xml,file://OUT/HOST.xml".
# Keys never go into git: OUT defaults to $CPOBU_HOME/dds-security.
#
# usage: tools/dds_bridge/dds_security.sh [--out OUT] [--days N] [--allow HOST:PUB:SUB]... HOST...
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
OUT=${CPOBU_HOME:-$HOME/.cache/cpobu}/dds-security DAYS=30 HOSTS=() ALLOWS=()
PLUGINS=${CPOBU_DDS_PLUGINS:-/usr/lib/x86_64-linux-gnu/libddsc0debian}
die() { echo "dds_security.sh: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT=${2:?--out needs a folder}; shift 2 ;;
    --days) DAYS=${2:?--days needs a number}; shift 2 ;;
    --allow) ALLOWS+=("${2:?--allow needs HOST:PUB:SUB}"); shift 2 ;;
    -h|--help) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) [[ "$1" =~ ^[A-Za-z0-9_]+$ ]] || die "host name '$1': letters, digits and _ only"; HOSTS+=("$1"); shift ;;
  esac
done
[ ${#HOSTS[@]} -ge 1 ] || die "name at least one host"
[[ "$DAYS" =~ ^[0-9]+$ ]] && [ "$DAYS" -ge 1 ] || die "--days must be a whole number >= 1"
command -v openssl >/dev/null || die "openssl not found (apt-get install openssl)"
for lib in auth ac crypto; do
  [ -f "$PLUGINS/libdds_security_$lib.so" ] || die "$PLUGINS/libdds_security_$lib.so missing (Debian libddsc0debian ships it)"
done
mkdir -p "$OUT" && chmod 700 "$OUT"
cd "$OUT"
ossl() { openssl "$@" 2>/dev/null; }

ca() { # NAME CN
  ossl ecparam -name prime256v1 -genkey -noout -out "$1.key"
  ossl req -x509 -new -key "$1.key" -sha256 -days "$DAYS" -subj "/C=NL/O=cpobu/CN=$2" -out "$1.pem"
}
ca identity_ca "cpobu identity CA"
ca permissions_ca "cpobu permissions CA"
ossl smime -sign -in "$ROOT/tools/dds_bridge/config/security/governance.xml" -text -out governance.p7s \
  -signer permissions_ca.pem -inkey permissions_ca.key

topics() { # comma-separated patterns -> <topic> lines
  local IFS=,; for t in $1; do printf '            <topic>%s</topic>\n' "$t"; done
}
from=$(date -u +%Y-%m-%dT%H:%M:%S -d '-1 day')
until=$(date -u +%Y-%m-%dT%H:%M:%S -d "+$DAYS days")
for h in "${HOSTS[@]}"; do
  ossl ecparam -name prime256v1 -genkey -noout -out "$h.key"
  ossl req -new -key "$h.key" -sha256 -subj "/C=NL/O=cpobu/CN=$h" -out "$h.csr"
  ossl x509 -req -in "$h.csr" -CA identity_ca.pem -CAkey identity_ca.key -CAcreateserial -sha256 \
    -days "$DAYS" -out "$h.pem"
  rm -f "$h.csr"
  pub='rt/cpobu/*' sub='rt/cpobu/*'
  for a in "${ALLOWS[@]+"${ALLOWS[@]}"}"; do
    IFS=: read -r ah ap as <<<"$a"
    [ "$ah" = "$h" ] && { pub=$ap; sub=$as; }
  done
  cat > "$h.permissions.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$h">
      <subject_name>CN=$h,O=cpobu,C=NL</subject_name>
      <validity><not_before>$from</not_before><not_after>$until</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish>
          <topics>
$(topics "$pub")
          </topics>
        </publish>
        <subscribe>
          <topics>
$(topics "$sub")
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  ossl smime -sign -in "$h.permissions.xml" -text -out "$h.permissions.p7s" -signer permissions_ca.pem \
    -inkey permissions_ca.key
  cat > "$h.xml" <<XML
<?xml version="1.0" encoding="UTF-8" ?>
<!-- DDS Security for cp-dds-bridge on $h (tools/dds_bridge/dds_security.sh). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <Security>
      <Authentication>
        <Library path="$PLUGINS/libdds_security_auth.so" initFunction="init_authentication" finalizeFunction="finalize_authentication" />
        <IdentityCA>file:$OUT/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:$OUT/$h.pem</IdentityCertificate>
        <PrivateKey>file:$OUT/$h.key</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="$PLUGINS/libdds_security_ac.so" initFunction="init_access_control" finalizeFunction="finalize_access_control" />
        <PermissionsCA>file:$OUT/permissions_ca.pem</PermissionsCA>
        <Governance>file:$OUT/governance.p7s</Governance>
        <Permissions>file:$OUT/$h.permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="$PLUGINS/libdds_security_crypto.so" initFunction="init_crypto" finalizeFunction="finalize_crypto" />
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
XML
done
chmod 600 ./*.key
echo "$OUT"
