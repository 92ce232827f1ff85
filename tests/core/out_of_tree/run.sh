#!/usr/bin/env bash
# usage: run.sh BUILD_DIR PLUGIN_SOURCE_DIR SCRATCH_DIR
set -euo pipefail
build="$1"
plugin_src="$2"
scratch="$3"
rm -rf "$scratch"
mkdir -p "$scratch"
prefix="$scratch/prefix"

cmake --install "$build" --prefix "$prefix" > "$scratch/install.log"
test -f "$prefix/lib/cmake/selfsim/selfsimConfig.cmake"

cmake -S "$plugin_src" -B "$scratch/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
  > "$scratch/configure.log"
cmake --build "$scratch/build" > "$scratch/build.log"
test -f "$scratch/build/selfsim_hello.so"

out="$("$prefix/bin/selfsim" plugins --plugin-path "$scratch/build" --describe sensor.hello_world)"
echo "$out"
grep -q "from plugin hello 0.3.0" <<< "$out"
grep -q "greeting (string), default \"hello\"" <<< "$out"

# And it runs in a config, next to the installed example plugin.
cat > "$scratch/hello.yaml" <<YAML
plugins:
  search_paths: [build, prefix/lib/selfsim/plugins]
  load: [hello]
scheduler: {rate_hz: 10, duration_s: 0.3}
components:
  - {name: hi, type: sensor.hello_world, params: {greeting: bonjour}}
YAML
run="$("$prefix/bin/selfsim" run "$scratch/hello.yaml")"
echo "$run"
grep -q "hi               greeted greeting=bonjour" <<< "$run"
echo "out-of-tree plugin: ok"
