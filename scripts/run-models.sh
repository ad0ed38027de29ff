#!/usr/bin/env bash
# Runs cases A, B and C at level 0 for every model (fem and the PCMM regular, cross and random
# particle models), then draws one figure per case with every model on it, in out/models/.
# Usage: scripts/run-models.sh [threads (default 2)]
set -euo pipefail
cd "$(dirname "$0")/.."
threads=${1:-2}
./scripts/setup.sh
out=out/models
mkdir -p "$out"
for case in gravity_column wave_bar uniaxial_compression; do
  dirs=()
  for model in fem regular cross random; do
    echo "run-models: $case --model $model"
    "build/apps/$case" --model "$model" --threads "$threads" --no-plot --out "$out/${case}_$model" \
      > "$out/${case}_$model.log"
    dirs+=("$out/${case}_$model")
  done
  /usr/bin/python3 scripts/plot_models.py "$case" "$out/$case.png" "${dirs[@]}"
done
