#!/usr/bin/env bash
# Installs the Debian packages the project needs (only those missing; apt-get as root, or through
# sudo) and builds everything in build/ (Release). Called by demo.sh and test.sh; safe to rerun.
set -euo pipefail
cd "$(dirname "$0")/.."

./scripts/install-packages.sh setup build-essential cmake pkg-config \
  libeigen3-dev libsuitesparse-dev libcgal-dev libvtk9-dev nlohmann-json3-dev libcli11-dev libhdf5-dev \
  libgtest-dev libgmock-dev libbenchmark-dev \
  python3 python3-matplotlib python3-numpy python3-jsonschema

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j"$(nproc)" >> build.log 2>&1 || { tail -50 build.log; exit 1; }
echo "setup: built in build/ (log in build.log)"
