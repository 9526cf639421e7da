#!/usr/bin/env bash
# Installs dependencies, builds Release with MPI, runs every test (ctest, including the mpirun tests, and
# the analysis pytest suite), then rebuilds with AddressSanitizer + UBSan (without MPI: the mpirun tests
# run in the Release build) and runs the C++ tests again (warnings are errors in both), then runs each
# libFuzzer target for FUZZ_SECONDS, default 60 (scripts/fuzz.sh: clang, ASan + UBSan, build-fuzz/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
jobs=$(nproc)
# Ninja for new build directories (an existing one keeps its generator): unlike make, it compiles a target's
# objects while the libraries it links are still building, so both cores stay busy beside the lanes units.
export CMAKE_GENERATOR=${CMAKE_GENERATOR:-Ninja}

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSALTATION_WERROR=ON -DSALTATION_MPI=ON
cmake --build build -j"$jobs"
(cd build && ctest --output-on-failure -j"$jobs")
PYTHONPATH=analysis SALTATION_BUILD_DIR="$PWD/build" /usr/bin/python3 -m pytest -q analysis/tests

# Benchmarks off: no test runs them, and they were a tenth of the sanitizer build's CPU time.
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSALTATION_SANITIZE=ON -DSALTATION_WERROR=ON \
      -DSALTATION_BUILD_BENCHMARKS=OFF
cmake --build build-sanitize -j"$jobs"
(cd build-sanitize && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j"$jobs")

bash scripts/fuzz.sh
