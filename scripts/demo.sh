#!/usr/bin/env bash
# Sets everything up, then runs the main job on its default scene: the wave bar (case C) until
# the blade/soil case exists. Extra arguments go to the case executable (e.g. --level 1).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
build/apps/wave_bar --out out/wave_bar "$@"
echo "demo: open out/wave_bar/blocks.pvd in ParaView; the figure is out/wave_bar/wave_bar.png"
