#!/usr/bin/env bash
# Installs every Debian package shoal needs to build, test and fuzz.
# Idempotent: packages already present are left alone; apt is only asked when
# something is missing, so repeated runs cost a few dpkg queries.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  clang libclang-rt-14-dev          # libFuzzer targets and sanitizers
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libfmt-dev libspdlog-dev libboost-dev libtbb-dev libsqlite3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libpugixml-dev                    # Supremica "Automata" XML reader
  libcairo2-dev                     # mission figure (SVG and PNG)
  libnlopt-dev libnlopt-cxx-dev     # certified gains: derivative-free search (C library, C++ header)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present" >&2
fi
