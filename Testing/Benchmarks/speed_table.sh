#!/bin/bash
# Regenerates the README's speed and memory table: builds the speed benchmark (Release, in build/,
# configuring it when needed), prints the machine, then the table for each size up to the given
# one (default 4 million triangles) and each SMP backend (Sequential, STDThread).
#
# Every size and backend runs in a process of its own (no measurement inherits the heap another
# left), and the whole sequence runs twice, minutes apart, keeping for each row the pass with the
# smaller total: on a shared virtual machine a noisy period can last longer than the 7 runs of one
# row (each figure is already the best of 7 runs within a process).
#
#   bash Testing/Benchmarks/speed_table.sh [max triangles] [passes, default 2]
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
rows=$(mktemp)
trap 'rm -f "$rows"' EXIT
for pass in $(seq "${2:-2}"); do
  for backend in Sequential STDThread; do
    for size in 10000 100000 1000000 4000000; do
      if [ "$size" -le "${1:-4000000}" ]; then
        build/bin/tritoquad_speed "$size" "$size" "$backend" | tail -n +3 | sed "s/^/$pass /" >>"$rows"
      fi
    done
  done
done
build/bin/tritoquad_speed 0 | head -2 # the header
# The best pass of each row (column 17 of a row is its total), in the order of the first pass.
awk -F'|' '{ key = $2 "|" $3 "|" $4 "|" $5; line = substr($0, index($0, "|"));
             if (!(key in best)) { order[++n] = key; best[key] = line; total[key] = $17 }
             else if ($17 + 0 < total[key] + 0) { best[key] = line; total[key] = $17 } }
           END { for (i = 1; i <= n; ++i) print best[order[i]] }' "$rows"
