cmake_minimum_required(VERSION 3.18)
project(saltation VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SALTATION_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SALTATION_BUILD_BENCHMARKS "Build the benchmark programs in bench/" ON)
option(SALTATION_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SALTATION_SANITIZE_ALL_WIDTHS "With SALTATION_SANITIZE, instrument every lane width, not only 1 and 8" OFF)
option(SALTATION_WERROR "Treat compiler warnings as errors (scripts/test.sh and CI turn it on)" OFF)
option(SALTATION_MPI "Build with OpenMPI: mpirun -np K saltation run splits the grains over K ranks" OFF)
option(SALTATION_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; everything built with ASan + UBSan)" OFF)
# Off in the instrumented builds: an extension module of an uninstrumented python3 cannot load ASan.
if(SALTATION_SANITIZE OR SALTATION_FUZZ)
  set(saltation_python_default OFF)
else()
  set(saltation_python_default ON)
endif()
option(SALTATION_PYTHON "Build the Python extension saltation._core (pybind11-dev, for /usr/bin/python3)"
       ${saltation_python_default})
if(SALTATION_PYTHON)
  # The layers' static libraries are linked into the extension, a shared object.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Dependencies)
include(Layers)

add_compile_options(-Wall -Wextra)
# No fused multiply-adds anywhere: the engine (flight/engine.hpp) gives the same bits at every lane width only if
# no translation unit contracts a*b+c (GCC would on the -mfma and -mavx512f ones).
add_compile_options(-ffp-contract=off)
# No errno from math calls (nothing reads it): otherwise GCC keeps every lane's sqrt a scalar call with a branch,
# since sqrt of a negative must set errno; the results are the same bits either way.
add_compile_options(-fno-math-errno)
if(SALTATION_WERROR)
  add_compile_options(-Werror)
endif()
if(SALTATION_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC 12 reports false -Wmaybe-uninitialized inside std::variant<std::string, ...> when instrumented
  # (GCC bug 105562 family); with SALTATION_WERROR it would fail the sanitizer build for no defect.
  add_compile_options(-Wno-maybe-uninitialized)
endif()

# The library, one target per layer; each links only the layers below it (cmake/Layers.cmake),
# so an upward #include does not compile.
# core/build_info.hpp: version, git commit and build type, regenerated at every build (cheap; the file
# is rewritten only when HEAD moves), so the commit in output files follows HEAD without a reconfigure.
if(SALTATION_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "saltation: SALTATION_FUZZ=ON needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++ "
                        "-DCMAKE_C_COMPILER=clang")
  endif()
  # Coverage instrumentation everywhere; only the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

set(build_info_cpp ${CMAKE_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(saltation_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${build_info_cpp}
          -DVERSION=${PROJECT_VERSION} -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -P ${CMAKE_SOURCE_DIR}/cmake/BuildInfo.cmake
  BYPRODUCTS ${build_info_cpp}
  COMMENT "Build info (git commit)" VERBATIM)
saltation_layer(core
  SOURCES src/core/files.cpp src/core/format.cpp src/core/progress.cpp src/core/suggest.cpp ${build_info_cpp}
  LINKS Eigen3::Eigen Boost::boost nlohmann_json::nlohmann_json fmt::fmt)
add_dependencies(saltation_core saltation_build_info)
saltation_layer(numerics
  SOURCES src/numerics/ar1_exit.cpp src/numerics/histogram.cpp src/numerics/random.cpp
  LINKS saltation_core)
saltation_layer(physics
  SOURCES src/physics/basset.cpp src/physics/bed.cpp src/physics/bed_row.cpp src/physics/landing.cpp src/physics/collision.cpp src/physics/drag.cpp src/physics/pocket.cpp
          src/physics/turbulence.cpp
  LINKS saltation_numerics)
saltation_layer(config
  SOURCES src/config/derived.cpp src/config/quantities.cpp src/config/scene.cpp src/config/schema.cpp
          src/config/schema_docs.cpp
  LINKS saltation_physics tomlplusplus::tomlplusplus)
# The flight engine, one generated unit per lane width and stepper (src/flight/engine_unit.cpp.in), each compiled
# for its instruction set into its own namespace (numerics/isa.hpp), so that no AVX code can reach a baseline
# template whatever the link order (tests/layering: the isa_symbols test checks the objects).
set(saltation_isa_1 baseline)
set(saltation_isa_2 baseline)
set(saltation_isa_4 avx2)
set(saltation_isa_8 avx512)
set(saltation_isa_flags_4 -mavx2 -mfma)
set(saltation_isa_flags_8 -mavx512f -mavx512dq -mavx2 -mfma)
set(saltation_engine_units "")
foreach(width 1 2 4 8)
  foreach(stepper dormand_prince:DormandPrince tsitouras:Tsitouras verner:Verner)
    string(REPLACE ":" ";" pair ${stepper})
    list(GET pair 0 SALTATION_STEPPER)
    list(GET pair 1 SALTATION_STEPPER_TYPE)
    set(SALTATION_WIDTH ${width})
    set(SALTATION_ISA_NAME ${saltation_isa_${width}})
    set(unit ${CMAKE_BINARY_DIR}/generated/engine_${SALTATION_STEPPER}_${width}.cpp)
    configure_file(src/flight/engine_unit.cpp.in ${unit} @ONLY)
    list(APPEND saltation_engine_units ${unit})
    # -O2, not Release's -O3: at -O3 GCC 12 leaves the step controller's error norm in scalar code and the
    # 8 lanes run 10 % slower (same bits); it also compiles faster.
    set(options ${saltation_isa_flags_${width}} $<$<CONFIG:Release>:-O2>)
    if(SALTATION_SANITIZE OR SALTATION_FUZZ)
      # Line tables only: reports keep file and line, and GCC skips variable tracking, which on the engine's
      # large inlined right-hand sides first runs out of its size limit and then starts over.
      list(APPEND options -g1)
    endif()
    if(SALTATION_SANITIZE AND NOT SALTATION_SANITIZE_ALL_WIDTHS AND (width EQUAL 2 OR width EQUAL 4))
      # ASan and UBSan on widths 1 and 8 (the engine is one template for every width); 2 and 4 are built plain
      # unless SALTATION_SANITIZE_ALL_WIDTHS (scripts/test.sh --full).
      list(APPEND options -fno-sanitize=address,undefined)
    endif()
    if(SALTATION_FUZZ)
      # The fuzz targets never fly a grain (fuzz_cli removes the commands' callbacks): the engine is only linked.
      list(APPEND options -O0)
    endif()
    set_source_files_properties(${unit} PROPERTIES COMPILE_OPTIONS "${options}"
                                COMPILE_DEFINITIONS SALTATION_ISA=${SALTATION_ISA_NAME})
  endforeach()
endforeach()
saltation_layer(flight
  SOURCES src/flight/forces.cpp src/flight/model.cpp src/flight/runner.cpp ${saltation_engine_units}
  LINKS saltation_config)
saltation_layer(ensemble
  SOURCES src/ensemble/ensemble.cpp src/ensemble/entrainment.cpp src/ensemble/grain_walk.cpp src/ensemble/rolling.cpp src/ensemble/parallel.cpp
          src/ensemble/pilot.cpp src/ensemble/recording.cpp src/ensemble/reduce.cpp src/ensemble/schedule.cpp
          src/ensemble/study.cpp src/ensemble/warnings.cpp
  LINKS saltation_flight OpenMP::OpenMP_CXX)
if(SALTATION_MPI)
  # Only parallel.cpp includes mpi.h (the C API; OMPI_SKIP_MPICXX keeps the deprecated C++ bindings out).
  target_link_libraries(saltation_ensemble PUBLIC MPI::MPI_C)
  target_compile_definitions(saltation_ensemble PRIVATE SALTATION_WITH_MPI OMPI_SKIP_MPICXX=1)
endif()
saltation_layer(io
  SOURCES src/io/ensemble_file.cpp src/io/h5file.cpp src/io/output_common.cpp src/io/report.cpp src/io/study_index.cpp
          src/io/sweep.cpp src/io/table.cpp src/io/trajectory_file.cpp
  LINKS saltation_ensemble HDF5::HDF5 ${HDF5_HL_LIBRARIES})

# The CLI: src/cli/*.cpp only parse arguments and call the library.
set(saltation_cli_sources src/cli/app.cpp src/cli/bed.cpp src/cli/check.cpp src/cli/collide.cpp src/cli/run.cpp
                          src/cli/help.cpp src/cli/options.cpp src/cli/schema.cpp src/cli/splash.cpp src/cli/study.cpp src/cli/trajectory.cpp)
add_executable(saltation src/cli/main.cpp ${saltation_cli_sources})
target_link_libraries(saltation PRIVATE saltation_io CLI11::CLI11)

if(SALTATION_FUZZ)  # scripts/fuzz.sh runs them, seeded with the committed scenes and fuzz/corpus/cli
  add_executable(fuzz_scene fuzz/fuzz_scene.cpp)
  target_link_libraries(fuzz_scene PRIVATE saltation_config)
  add_executable(fuzz_cli fuzz/fuzz_cli.cpp ${saltation_cli_sources})
  target_link_libraries(fuzz_cli PRIVATE saltation_io CLI11::CLI11)
  foreach(target fuzz_scene fuzz_cli)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

if(SALTATION_BUILD_BENCHMARKS)
  foreach(bench_name bench_ensemble bench_integrator bench_precision bench_threshold)
    add_executable(${bench_name} bench/${bench_name}.cpp)
    target_link_libraries(${bench_name} PRIVATE saltation_io)
  endforeach()
  # bench_lane_math compares the vector math libraries of Debian (libsleef-dev, libhwy-dev, libxsimd-dev) with
  # ours; built only where they are installed, since the engine itself needs none of them.
  find_path(SLEEF_INCLUDE_DIR sleef.h)
  find_library(SLEEF_LIBRARY sleef)
  find_path(HWY_INCLUDE_DIR hwy/contrib/math/math-inl.h)
  find_path(XSIMD_INCLUDE_DIR xsimd/xsimd.hpp)
  if(SLEEF_INCLUDE_DIR AND SLEEF_LIBRARY AND HWY_INCLUDE_DIR AND XSIMD_INCLUDE_DIR)
    add_executable(bench_lane_math bench/bench_lane_math.cpp bench/bench_lane_math_avx2.cpp bench/bench_lane_math_avx512.cpp)
    # The engine's flags (lanes_w4/w8.cpp, generic tuning) plus what Highway's static AVX2 and AVX3 targets need.
    set(hwy_avx2_flags "-mavx2;-mfma;-mbmi;-mbmi2;-mf16c;-maes;-mpclmul")
    set_source_files_properties(bench/bench_lane_math_avx2.cpp PROPERTIES COMPILE_OPTIONS "${hwy_avx2_flags}")
    set_source_files_properties(bench/bench_lane_math_avx512.cpp PROPERTIES
                                COMPILE_OPTIONS "-mavx512f;-mavx512dq;-mavx512vl;-mavx512bw;${hwy_avx2_flags}")
    target_include_directories(bench_lane_math PRIVATE ${SLEEF_INCLUDE_DIR} ${HWY_INCLUDE_DIR} ${XSIMD_INCLUDE_DIR})
    target_link_libraries(bench_lane_math PRIVATE saltation_numerics ${SLEEF_LIBRARY})
  endif()
endif()

# cmake --install build --prefix P: P/bin/saltation and the Python package `saltation` in P/lib/saltation/python
# (docs/install.md: PATH=P/bin, PYTHONPATH=P/lib/saltation/python); `--component python` installs the package
# alone (python/tests/conftest.py).
install(TARGETS saltation RUNTIME DESTINATION bin)
install(DIRECTORY python/saltation DESTINATION lib/saltation/python COMPONENT python
        PATTERN __pycache__ EXCLUDE PATTERN "*.pyc" EXCLUDE)
if(SALTATION_PYTHON)
  # The interpreter with numpy, h5py and xarray (Debian's), not the first python3 on PATH.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  # NO_EXTRAS: no link-time optimisation, which would spend a minute re-optimising the linked library.
  pybind11_add_module(saltation_python MODULE NO_EXTRAS src/python/module.cpp)
  set_target_properties(saltation_python PROPERTIES OUTPUT_NAME _core
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/saltation)
  target_link_libraries(saltation_python PRIVATE saltation_io)
  install(TARGETS saltation_python LIBRARY DESTINATION lib/saltation/python/saltation COMPONENT python)
endif()

if(SALTATION_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  # The install rules, tried into a scratch prefix: P/bin/saltation --version runs, the package is there.
  add_test(NAME install_into_prefix
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                   -DPREFIX=${CMAKE_BINARY_DIR}/install-test -DVERSION=${PROJECT_VERSION}
                   -P ${CMAKE_SOURCE_DIR}/cmake/InstallCheck.cmake)
  set_tests_properties(install_into_prefix PROPERTIES LABELS install)
endif()
