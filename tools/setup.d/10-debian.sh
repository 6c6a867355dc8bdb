#!/usr/bin/env bash
# Debian packages. One list; a package is installed only if dpkg lacks it.
set -euo pipefail
PKGS=(
  build-essential cmake ninja-build pkg-config git
  liblcm-dev liblcm-bin liblcm-java libglib2.0-dev      # LCM 1.3.1 (lcm.pc needs glib)
  openjdk-17-jdk-headless openjdk-17-jre libjchart2d-java # types jar, lcm-spy GUI + decoder
  cyclonedds-dev cyclonedds-tools                      # DDS bridge, idlc
  libcmocka-dev libopencv-dev libeigen3-dev libcjson-dev libturbojpeg0-dev
  libssl-dev                                           # OpenSSL 3: ECDSA P-256 (obu/sec)
  libsystemd-dev                                       # sd_notify readiness + watchdog (obu/common/cp_service.c)
  clang-14 libfuzzer-14-dev libclang-rt-14-dev llvm-14 # fuzz build: libFuzzer, sanitizer runtimes, coverage
  iproute2 util-linux procps                           # netns.sh
  stress-ng                                            # the timing tests' CPU hog
  xvfb x11-utils xdotool imagemagick                   # headless lcm-spy checks
  chromium fonts-dejavu-core                           # the run report's browser test, its fonts
  socat                                                # foxglove.sh: the WebSocket out of the namespace
  python3 python3-venv python3-dev
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  say "debian: all ${#PKGS[@]} packages present"
  exit 0
fi
if [ "$CHECK" = 1 ]; then echo "setup: missing debian packages: ${missing[*]}"; exit 1; fi
[ "$(id -u)" = 0 ] || die "debian packages missing (${missing[*]}) and not root: run as root or install them"
say "debian: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq || die "apt-get update failed"
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null || die "apt-get install ${missing[*]} failed"
for p in "${missing[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || die "debian package $p did not install"
done
say "debian: installed ${#missing[@]} packages"
