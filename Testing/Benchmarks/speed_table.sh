#!/bin/bash
# Regenerates the README's speed and memory table: builds the speed benchmark (Release, in build/,
# configuring it when needed) and prints the machine, then the table for every size up to the
# given one (default 4 million triangles), for the Sequential and STDThread SMP backends.
#
#   bash Testing/Benchmarks/speed_table.sh [max triangles] [min triangles]
set -euo pipefail
cd "$(dirname "$0")/../.."
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build --target tritoquad_speed >/dev/null
model=$(lscpu | sed -n 's/^Model name: *//p' | head -1)
echo "Machine: ${model:-unknown CPU}, $(nproc) cores, $(free -g | awk '/^Mem:/ {print $2}') GiB;" \
  "$(lsb_release -ds 2>/dev/null || echo Linux); Release build."
echo
build/bin/tritoquad_speed "${1:-4000000}" "${2:-0}"
