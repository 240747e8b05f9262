#!/usr/bin/env bash
set -euo pipefail
build="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
cmake -S "$src/examples/out_of_tree_plugin" -B "$work/plugin" -DCMAKE_BUILD_TYPE=Release \
  -Docelot_DIR="$prefix/lib/cmake/ocelot" > "$work/configure.log"
cmake --build "$work/plugin" > "$work/build.log"
export OCELOT_PLUGIN_PATH="$work/plugin"
listing="$("$prefix/bin/ocelot" plugins)"
echo "$listing" | grep -q "smooth_effort" || { echo "smooth_effort not listed"; echo "$listing"; exit 1; }
echo "$listing" | grep -q "$work/plugin/libocelot_smooth_effort.so" || { echo "wrong library"; exit 1; }
"$prefix/bin/ocelot" run "$src/examples/out_of_tree_plugin/problem.yaml" --output "$work/out"
grep -q '"status": "success"' "$work/out/summary.json"
echo "out-of-tree plugin built against $prefix and loaded by name: ok"
