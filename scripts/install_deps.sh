#!/usr/bin/env bash
# Installs every Debian 12 package pdlvo needs to build, test and benchmark.
# Idempotent: re-running it only refreshes the package lists.
set -euo pipefail

packages=(
  build-essential cmake ccache pkg-config git
  libceres-dev libeigen3-dev
  libopencv-dev libpcl-dev
  libgoogle-glog-dev libgflags-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev
  libmatio-dev
  time  # bench/memory_growth.sh: peak RSS
  python3-numpy python3-pandas python3-opencv  # scripts/pandaset_to_pdlvo.py
)

sudo_cmd=()
if [[ "$(id -u)" -ne 0 ]]; then sudo_cmd=(sudo); fi

export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update
"${sudo_cmd[@]}" apt-get install -y "${packages[@]}"
