#!/usr/bin/env bash
# Installs exactly the Debian 12 packages FourD's build and tests need. Idempotent: when all
# are present it only runs dpkg-query (well under a second).
set -euo pipefail
packages=(g++ cmake make pkg-config
  libeigen3-dev libfftw3-dev libhdf5-dev libopencv-dev libgsl-dev catch2
  libtomlplusplus-dev libcli11-dev libfmt-dev libsegyio-dev nlohmann-json3-dev
  libgmsh-dev libsuitesparse-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
