#!/usr/bin/env bash
# One libFuzzer campaign (docs/testing.md "Fuzzing"): fuzz/campaign.sh HARNESS [SECONDS] [LOGDIR]
# HARNESS is scene, mesh or particles; the harnesses are taken from $CDEM_FUZZ_BIN, by default
# build-fuzz/fuzz/ (CDEM_FUZZ=ON): a copy keeps a campaign on its code while the tree is rebuilt.
# New inputs go to LOGDIR/HARNESS/corpus (the committed seeds in fuzz/corpus/HARNESS are only read),
# findings to LOGDIR/HARNESS/artifacts; the log is LOGDIR/HARNESS.log. The campaign goes on past a
# finding (fork mode), so that one run collects them all.
set -euo pipefail
cd "$(dirname "$0")/.."
h=$1
seconds=${2:-3600}
logs=${3:-fuzz-logs}
mkdir -p "$logs/$h/corpus" "$logs/$h/artifacts"
export OMP_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1:fast_unwind_on_malloc=0
export UBSAN_OPTIONS=halt_on_error=1:abort_on_error=1:print_stacktrace=1:suppressions=$PWD/tests/sanitizers/ubsan.supp
export LSAN_OPTIONS=suppressions=$PWD/tests/sanitizers/lsan.supp
# Suppressions match function names, so the runtime must find a symbolizer: clang 16's does not
# find Debian's llvm-symbolizer by itself.
export ASAN_SYMBOLIZER_PATH=${ASAN_SYMBOLIZER_PATH:-$(command -v llvm-symbolizer-16 || command -v llvm-symbolizer)}
export TMPDIR=$(mktemp -d)
bin=${CDEM_FUZZ_BIN:-build-fuzz/fuzz}
exec nice -n 19 "$bin"/fuzz_"$h" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
  -max_total_time="$seconds" -timeout=2 -rss_limit_mb=2048 -dict=fuzz/"$h".dict \
  -artifact_prefix="$logs/$h/artifacts/" "$logs/$h/corpus" fuzz/corpus/"$h" > "$logs/$h.log" 2>&1
