#!/usr/bin/env bash
# Installs dependencies, builds Release and runs the main job on the default scene.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)" --target saltation
mkdir -p out
./build/saltation run experiments/default.toml -o out/default.h5 "$@"
