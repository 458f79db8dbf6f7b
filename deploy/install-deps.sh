#!/usr/bin/env bash
# Installs, with apt, exactly the Debian 12 packages the Tiago kitchen stack
# builds and runs with. Does nothing when they are all present.
# Usage: deploy/install-deps.sh [--check]   (--check: only report what is missing)
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  # Middleware: Fast DDS 2.9, its CDR library, the IDL generator and CLI.
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  # fastddsgen is a Java program: it needs a JRE at build time.
  default-jre-headless
  # Physics and maths.
  libsimbody-dev libeigen3-dev
  # Perception.
  libopencv-dev
  # Planning; OMPL's CMake config names these Boost and ODE libraries
  # without depending on them (facts/build.md).
  libompl-dev libboost-filesystem-dev libboost-serialization-dev
  libboost-system-dev libode-dev
  # Tests and benchmarks.
  libgtest-dev libbenchmark-dev
  # Small helpers.
  libyaml-cpp-dev libspdlog-dev libfmt-dev libcli11-dev libtinyxml2-dev
  # The mission's result file (tiago_evaluate), tiago_bt's checkpoint.
  nlohmann-json3-dev
  # The two-host test (tests/e2e/multihost.sh): network namespaces, and
  # packet loss between them (this kernel has no netem).
  iproute2 nftables
  # Another DDS vendor for the interop test (tests/interop): Cyclone DDS's
  # library and its IDL compiler, idlc.
  cyclonedds-dev cyclonedds-tools
)

if [[ "${1:-}" == "--help" || "${1:-}" == "-h" ]]; then
  sed -n '2,4p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages are present"
  exit 0
fi

if [[ "${1:-}" == "--check" ]]; then
  echo "install-deps: missing: ${missing[*]}"
  exit 1
fi

if [[ $(id -u) -ne 0 ]]; then
  echo "install-deps: missing ${missing[*]}; run as root (or with sudo) to install them" >&2
  exit 1
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
