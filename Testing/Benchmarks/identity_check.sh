#!/bin/bash
# Checks that a change of the code leaves every output as it was: builds the tree at BASE (a git
# revision, default HEAD) in a temporary worktree, and the working tree, each with the digest
# program TriToQuadIdentity.cxx of the working tree, runs both (every mode on every sample mesh
# and on the benchmark meshes) and compares the digests line by line.
#
#   bash Testing/Benchmarks/identity_check.sh [BASE] [large]
#
# (large: also the million-triangle benchmark meshes). Exits non-zero when any output differs.
set -euo pipefail
cd "$(dirname "$0")/../.."
base=${1:-HEAD}
large=${2:-}
vtk_dir=/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11/vtk
work=$(mktemp -d)
trap 'git worktree remove --force "$work/base" >/dev/null 2>&1 || true; rm -rf "$work"' EXIT

# One build per tree: VTK only, Release, with the digest program added to its Testing/.
build_digest() { # source dir, build dir
  [ "$1" = . ] || cp Testing/Benchmarks/TriToQuadIdentity.cxx "$1/Testing/Benchmarks/"
  if ! grep -q "add_executable(tritoquad_identity" "$1/Testing/CMakeLists.txt"; then
    printf '%s\n' 'add_executable(tritoquad_identity Benchmarks/TriToQuadIdentity.cxx)' \
      'target_link_libraries(tritoquad_identity PRIVATE tritoquad_test_helpers)' \
      >>"$1/Testing/CMakeLists.txt"
  fi
  cmake -S "$1" -B "$2" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTRITOQUAD_USE_PARAVIEW=OFF \
    -DTRITOQUAD_WRAP_PYTHON=OFF -DVTK_DIR="$vtk_dir" >/dev/null
  cmake --build "$2" --target tritoquad_identity >/dev/null
}

git worktree add --detach "$work/base" "$base" >/dev/null 2>&1
build_digest "$work/base" "$work/build-base"
build_digest . build-identity
echo "base $(git rev-parse --short "$base"), working tree on $(git rev-parse --short HEAD)$(git diff --quiet HEAD || echo ' + changes')"
"$work/build-base/bin/tritoquad_identity" $large >"$work/base.txt"
build-identity/bin/tritoquad_identity $large >"$work/new.txt"
runs=$(wc -l <"$work/base.txt")
if diff "$work/base.txt" "$work/new.txt" >"$work/diff.txt"; then
  echo "identity: all $runs runs give the same output (points, cells, point, cell and field data)"
else
  cat "$work/diff.txt"
  echo "identity: outputs differ ($(grep -c '^>' "$work/diff.txt") of $runs runs)"
  exit 1
fi
