#!/usr/bin/env bash
# Sets everything up, then runs the whole test suite through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
# ctest runs as many tests at once as there are cores, and tests use OpenMP threads too: passive
# waiting keeps the oversubscribed threads from spinning at every barrier (it halved the PCMM
# tests' time). Results do not depend on it.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}
ctest --test-dir build --output-on-failure -j"$(nproc)"
# The installed package, used from a project of its own (examples/consumer).
./scripts/test-install.sh
