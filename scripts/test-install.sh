#!/usr/bin/env bash
# Installs the built libraries into a scratch prefix and builds and runs examples/consumer, a
# project of its own, against the installed package (find_package(cdem), cdem::coupling).
# Needs a build in build/ (scripts/setup.sh). Usage: scripts/test-install.sh [PREFIX]
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=${1:-build/install}
cmake --install build --prefix "$prefix" > build/install.log
cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH="$PWD/$prefix" -DCMAKE_BUILD_TYPE=Release > build/consumer.log
cmake --build build/consumer -j"$(nproc)" >> build/consumer.log
build/consumer/consumer
echo "test-install: examples/consumer built against $prefix and ran"
