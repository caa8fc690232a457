#!/usr/bin/env bash
# Installs what rbpf-slam needs to build and test on Debian 12, if missing:
#   tools/install-deps.sh [MORE_PACKAGES...]
# (LCM: the library, lcm-gen / lcm-logger / lcm-logplayer / lcm-spy, and
# lcm.jar with a JDK for the lcm-spy classes.)
set -euo pipefail
packages=(cmake g++ make libeigen3-dev zlib1g-dev libgtest-dev libcli11-dev nlohmann-json3-dev
          liblcm-dev liblcm-bin liblcm-java libjchart2d-java default-jdk-headless python3-venv ccache "$@")
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
