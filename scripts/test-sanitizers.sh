#!/usr/bin/env bash
# Builds the tests with AddressSanitizer + UndefinedBehaviorSanitizer (CMake preset `asan`, in
# build-asan/) and runs them through ctest. Any finding fails the run: the sanitizer options are in
# CMakePresets.json (test preset `asan`), the suppressions in tests/sanitizers/. docs/testing.md
# says what is covered and what is left out. Installs only the Debian packages that are missing.
set -euo pipefail
cd "$(dirname "$0")/.."

# GCC 12's own sanitizer runtimes (the compiler of the normal build, and its libgomp).
./scripts/install-packages.sh test-sanitizers build-essential cmake pkg-config libasan8 libubsan1 \
  libeigen3-dev libsuitesparse-dev libcgal-dev libvtk9-dev nlohmann-json3-dev libcli11-dev libhdf5-dev libgtest-dev libgmock-dev

jobs=${CDEM_JOBS:-$(nproc)}
mkdir -p build-asan
log=build-asan/build.log
# Only cdem_tests and the case executables it runs (the build preset's target), not the benchmarks.
cmake --preset asan > "$log" 2>&1 || { cat "$log"; exit 1; }
cmake --build --preset asan -j"$jobs" >> "$log" 2>&1 || { tail -50 "$log"; exit 1; }
echo "test-sanitizers: built in build-asan/ (log in $log)"

# The test preset sets ASAN_OPTIONS, UBSAN_OPTIONS and LSAN_OPTIONS, and leaves out the case runs
# that are too slow under the sanitizers (docs/testing.md).
ctest --preset asan -j"$jobs" "$@"
