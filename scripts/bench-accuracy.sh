#!/usr/bin/env bash
# Run time against error: runs cases A (gravity_column) and C (wave_bar) at several levels for each
# model, then writes out/accuracy/accuracy.csv, accuracy.md and accuracy.png (error against wall
# time, log-log). Usage: [MODELS="fem regular cross random"] scripts/bench-accuracy.sh [max_level (2)] [threads (2)]
# MODELS defaults to "fem regular cross"; the random packings take minutes per run at level 1 and up.
set -euo pipefail
cd "$(dirname "$0")/.."
max_level=${1:-2}
threads=${2:-2}
./scripts/setup.sh
out=out/accuracy
mkdir -p "$out"
for model in ${MODELS:-fem regular cross}; do
  for level in $(seq 0 "$max_level"); do
    for case in gravity_column wave_bar; do
      echo "bench-accuracy: $case --model $model --level $level"
      "build/apps/$case" --model "$model" --level "$level" --threads "$threads" \
        --out "$out/${case}_${model}_l${level}" > "$out/${case}_${model}_l${level}.log"
    done
  done
done
/usr/bin/python3 scripts/accuracy_table.py "$out"
