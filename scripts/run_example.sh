#!/usr/bin/env bash
# Installs the dependencies, builds needleplan, plans a problem (the paper's Example 1 by
# default) and renders its pictures. Usage: scripts/run_example.sh [PROBLEM.json] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
problem=${1:-examples/paper_example1.json}
out=${2:-out/$(basename "$problem" .json)}
scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build build -j"$(nproc)" --target needleplan_cli
mkdir -p "$out"
status=0
./build/needleplan plan "$problem" -o "$out/plan.json" --map "$out/map.csv" --path "$out/path.csv" \
    --slicer "$out/slicer" || status=$?
if [ "$status" -gt 2 ] || [ "$status" -eq 1 ]; then exit "$status"; fi
/usr/bin/python3 scripts/plot_results.py --problem "$problem" --plan "$out/plan.json" --map "$out/map.csv" \
    --path "$out/path.csv" --out "$out" --slicer "$out/slicer"
echo "plan, damage map and pictures: $out/{plan.json,map.csv,path.csv,min_damage_map.png,order_maps.png,needle_path_3d.png}"
if [ "$status" -eq 0 ]; then echo "3D Slicer files (drag them into Slicer): $out/slicer/"; fi
exit "$status"
