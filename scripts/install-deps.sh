#!/usr/bin/env bash
# Installs every Debian package that building and testing ldvrig needs.
# Idempotent: packages already present are left alone; safe to rerun.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git time python3 python3-yaml jq
  clang libclang-rt-14-dev
  zlib1g-dev libmatio-dev python3-scipy python3-pandas python3-matplotlib libeigen3-dev libcli11-dev nlohmann-json3-dev libfmt-dev libspdlog-dev libtomlplusplus-dev
  libmodbus-dev mbpoll socat
  libusb-1.0-0-dev umockdev libumockdev-dev libglib2.0-dev libreaderwriterqueue-dev libisal-dev
  libsqlite3-dev libpq-dev postgresql libssl-dev libcpp-httplib-dev chromium
  libgtest-dev libgmock-dev libbenchmark-dev libxml2-utils
  gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "install-deps: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
else
  echo "install-deps: all ${#packages[@]} packages present"
fi
