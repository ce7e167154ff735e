#!/usr/bin/env bash
# Install the build tree into a fresh prefix, build the downstream project against it with
# find_package(TriToQuad), run it; with ParaView, also load the installed plugin in pvpython
# through PV_PLUGIN_PATH.  Usage: run.sh BUILD_DIR SOURCE_DIR WITH_PARAVIEW
set -euo pipefail
build=$1 source=$2 with_paraview=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$source/Testing/Downstream" -B "$work/build" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
cmake --build "$work/build" > "$work/build.log"
"$work/build/downstream"
if [ "$with_paraview" = ON ]; then
  plugin_dir=$(echo "$work"/prefix/lib*/paraview-*/plugins/TriToQuadPlugin)
  test -f "$plugin_dir/TriToQuadPlugin.so"
  PV_PLUGIN_PATH="$plugin_dir" pvpython --force-offscreen-rendering \
    "$source/Testing/Python/TestInstalledPlugin.py" "$source/Data/torus.vtp"
fi
echo "downstream: OK"
