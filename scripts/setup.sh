#!/usr/bin/env bash
# Installs what topomatch needs to build and test, from Debian's packages, when it is missing.
# Runs apt-get as root (or through sudo); does nothing when every package is already there.
set -euo pipefail
packages=(build-essential cmake pkg-config libeigen3-dev libtinyobjloader-dev libassimp-dev libgtest-dev
          libgmock-dev libbenchmark-dev python3 python3-numpy python3-pot python3-scipy xz-utils python3-pytest
          python3-distributed
          clang-14 libclang-rt-14-dev libflann-dev liblz4-dev)
# The Rust binding's tests need cargo: Debian's, unless a toolchain is already there (rustup's).
command -v cargo >/dev/null || [ -x "$HOME/.cargo/bin/cargo" ] || packages+=(cargo)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
