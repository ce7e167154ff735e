#!/bin/bash
# The speed and memory table on meshes as meshers make them: generates them with Gmsh
# (make_user_meshes.py; needs python3-gmsh) in build/user-meshes when missing, builds the speed
# benchmark, and prints one table: for each SMP backend and mesh, in a process of its own, the
# quad-dominant and conforming conversions with their stage times, against vtkPolyDataNormals in
# the same process (columns as in speed_table.sh; each figure the best of 7 runs). Each kind of
# mesh runs its sizes in turn, so that the rows whose times are compared across sizes (the
# 4 million / 1 million time) run minutes apart, in one period of the machine, not a quarter of
# an hour apart.
#
#   bash Testing/Benchmarks/user_mesh_table.sh [triangles ...]   (default: 10000 100000 1000000 4000000)
set -euo pipefail
cd "$(dirname "$0")/../.."
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(10000 100000 1000000 4000000)
if [ ! -f build/CMakeCache.txt ]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build --target tritoquad_speed >/dev/null
for n in "${sizes[@]}"; do
  if [ ! -f "build/user-meshes/torus_${n}.vtp" ]; then
    /usr/bin/python3 Testing/Benchmarks/make_user_meshes.py build/user-meshes "$n" >/dev/null
  fi
done
meshes=()
for kind in frontal_square frontal_square_shuffled torus; do
  for n in "${sizes[@]}"; do
    meshes+=("build/user-meshes/${kind}_${n}.vtp")
  done
done
model=$(lscpu | sed -n 's/^Model name: *//p' | head -1)
echo "Machine: ${model:-unknown CPU}, $(nproc) cores, $(free -g | awk '/^Mem:/ {print $2}') GiB;" \
  "$(lsb_release -ds 2>/dev/null || echo Linux); Release build."
echo
build/bin/tritoquad_speed --files Sequential | head -2 # the header
for backend in Sequential STDThread; do
  for mesh in "${meshes[@]}"; do
    build/bin/tritoquad_speed --files "$backend" "$mesh" | tail -n +3
  done
done
