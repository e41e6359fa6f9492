#!/usr/bin/env bash
# Installs every Debian package bearingtwin needs. Safe to run again: apt-get skips what is
# already installed. Runs `apt-get update` first, as a fresh Debian 12 machine needs it.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libceres-dev libeigen3-dev libnlopt-cxx-dev libfftw3-dev libcli11-dev nlohmann-json3-dev
  libmatio-dev zlib1g-dev libsundials-dev libgtest-dev libgmock-dev libbenchmark-dev
  python3-numpy python3-scipy python3-pandas time bc
  clang libclang-rt-14-dev llvm-14 clang-format-14
  libopenmpi-dev openmpi-bin
  pybind11-dev python3-pybind11 python3-dev python3-pytest chromium python3-pil
)
# clang with compiler-rt (libFuzzer, ASan, UBSan) and llvm-symbolizer: the sanitizer and fuzz
# stages of scripts/test.sh (docs/reliability.md). Open MPI: fleet runs under mpirun
# (docs/fleet.md); optional at build time. pybind11 and pytest: the Python module and its
# tests (docs/python.md); chromium and python3-pil (reads its screenshots): the headless check of
# the HTML reports (docs/install.md).

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
