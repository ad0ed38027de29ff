#!/usr/bin/env bash
# Run time against error: runs cases A (gravity_column) and C (wave_bar) at several levels for every
# model this build has, then writes out/accuracy/accuracy.csv, accuracy.md and accuracy.png (error
# against wall time, log-log). Usage: scripts/bench-accuracy.sh [max_level (default 2)] [threads (default 2)]
set -euo pipefail
cd "$(dirname "$0")/.."
max_level=${1:-2}
threads=${2:-2}
./scripts/setup.sh
out=out/accuracy
mkdir -p "$out"
for model in fem; do
  for level in $(seq 0 "$max_level"); do
    for case in gravity_column wave_bar; do
      echo "bench-accuracy: $case --model $model --level $level"
      "build/apps/$case" --model "$model" --level "$level" --threads "$threads" --no-plot \
        --out "$out/${case}_${model}_l${level}" > "$out/${case}_${model}_l${level}.log"
    done
  done
done
/usr/bin/python3 scripts/accuracy_table.py "$out"
