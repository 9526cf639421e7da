#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang, ASan and UBSan in build-fuzz/, and runs each for
# FUZZ_SECONDS (default 60), at -O0 (the build is most of its time; coverage guides the search all the same):
# fuzz_scene seeded with the committed scenes (experiments/*.toml,
# experiments/validation/*.toml, fuzz/corpus/scene), fuzz_cli with the command lines of fuzz/corpus/cli
# (arguments separated by NUL bytes). A finding stops with its input in build-fuzz/crash-*; commit it as
# a regression test (tests/config/test_fuzz_inputs.cpp, inputs in tests/config/fuzz/). libFuzzer first replays
# the whole corpus, so every committed input is checked even in a short run.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-60}
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
      "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O0 -g1 -DNDEBUG" -DSALTATION_FUZZ=ON -DSALTATION_BUILD_TESTS=OFF \
      -DSALTATION_BUILD_BENCHMARKS=OFF
cmake --build build-fuzz -j"$(nproc)" --target fuzz_scene fuzz_cli
corpus=build-fuzz/corpus
mkdir -p "$corpus/scene" "$corpus/cli"
cp experiments/*.toml experiments/validation/*.toml fuzz/corpus/scene/* "$corpus/scene/"
cp fuzz/corpus/cli/* "$corpus/cli/"
for target in scene cli; do
  echo "fuzz_$target: $seconds s"
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "build-fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="build-fuzz/crash-$target-" "$corpus/$target"
done
