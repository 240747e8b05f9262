#!/usr/bin/env bash
# Set-up command 1: install what is missing, build, and run the main job.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
mkdir -p "$root/build"
"$root/scripts/build.sh"
main_job="${OCELOT_MAIN_JOB:-$root/robots/lynx/walking.yaml}"
out="${OCELOT_OUTPUT:-$root/out/main}"
echo "running: build/bin/ocelot run $main_job --output $out"
"$root/build/bin/ocelot" run "$main_job" --output "$out" "$@"
echo "results: $out/summary.json and $out/trajectory.csv"
