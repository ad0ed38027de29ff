#!/usr/bin/env bash
# Regenerates the pictures in docs/img/ from fresh level-0 runs of cases A, B and C:
# the case figures (scripts/plot_case.py) and field snapshots rendered from the VTK output with
# VTK's own reader (scripts/render_frame.py), which also shows that ParaView reads the files.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
out=out/figures
img=docs/img
mkdir -p "$out" "$img"
py=/usr/bin/python3
build/apps/gravity_column --out "$out/gravity_column" > "$out/gravity_column.log"
build/apps/wave_bar --out "$out/wave_bar" > "$out/wave_bar.log"
build/apps/uniaxial_compression --out "$out/uniaxial_compression" > "$out/uniaxial_compression.log"
build/apps/uniaxial_compression --scene scenes/uniaxial_compression_cross.json \
  --out "$out/uniaxial_compression_cross" > "$out/uniaxial_compression_cross.log"
# The executables draw nothing: each case's PNG comes from its output folder.
for run in gravity_column wave_bar uniaxial_compression uniaxial_compression_cross; do
  $py scripts/plot_case.py "${run%_cross}" "$out/$run"
done
cp "$out/gravity_column/gravity_column.png" "$img/gravity_column.png"
cp "$out/wave_bar/wave_bar.png" "$img/wave_bar.png"
cp "$out/uniaxial_compression/uniaxial_compression.png" "$img/uniaxial_compression.png"
cp "$out/uniaxial_compression_cross/uniaxial_compression.png" "$img/uniaxial_compression_cross.png"
$py scripts/render_frame.py "$out/wave_bar/blocks.pvd" sxx "$img/wave_bar_sxx.png" --frame 6 --xlim 0 14 \
  --units-scale 1e-6 --units MPa
$py scripts/render_frame.py "$out/gravity_column/blocks.pvd" syy "$img/gravity_column_syy.png" --scale 20000 \
  --units-scale 1e-6 --units MPa
$py scripts/render_frame.py "$out/uniaxial_compression/blocks.pvd" plastic_strain "$img/uniaxial_plastic_strain.png" --cell
$py scripts/render_frame.py "$out/uniaxial_compression_cross/blocks.pvd" plastic_strain \
  "$img/uniaxial_cross_plastic_strain.png" --cell
echo "make-figures: pictures in $img"
