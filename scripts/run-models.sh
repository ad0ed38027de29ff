#!/usr/bin/env bash
# Runs cases A, B and C at level 0 for every model: fem, the PCMM regular, cross and random
# particle models, and the random packing with the even cover; for case B also the cross-mesh
# scene with its FEM model and the cross packing at the paper's delta and at delta = R. Then draws
# one figure per case with every model on it, and the table of each PCMM model's difference from
# the FEM model of its scene (vs_fem.md), in out/models/.
# Usage: scripts/run-models.sh [threads (default 2)]
set -euo pipefail
cd "$(dirname "$0")/.."
threads=${1:-2}
./scripts/setup.sh
out=out/models
mkdir -p "$out"
all=()
dirs=()
# run CASE SCENE MODEL: one run into out/models/<scene>_<model>.
run() {
  echo "run-models: $1 --scene scenes/$2.json --model $3"
  "build/apps/$1" --scene "scenes/$2.json" --model "$3" --threads "$threads" --out "$out/${2}_$3" \
    > "$out/${2}_$3.log"
  dirs+=("$out/${2}_$3")
}
for case in gravity_column wave_bar uniaxial_compression; do
  dirs=()
  for model in fem regular cross random random_even; do run "$case" "$case" "$model"; done
  if [ "$case" = uniaxial_compression ]; then
    for model in fem cross cross_delta_r; do run "$case" uniaxial_compression_cross "$model"; done
  fi
  /usr/bin/python3 scripts/plot_models.py "$case" "$out/$case.png" "${dirs[@]}"
  all+=("${dirs[@]}")
done
# Each PCMM model against the FEM model of its scene (out/models/vs_fem.csv and .md).
/usr/bin/python3 scripts/compare_models.py "$out/vs_fem" "${all[@]}"
