#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs the Debian 12 packages mpg builds with (run as root). Skips apt when all are present.
set -euo pipefail
packages=(cmake ninja-build g++ make tao-pegtl-dev libeigen3-dev libfmt-dev catch2 libcli11-dev
          nlohmann-json3-dev libtbb-dev strace python3
          pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib help2man
          libcairo2-dev pkg-config libgraphviz-dev chromium clang libclang-rt-14-dev
          clang-format clang-tidy dpkg-dev lintian)
missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
