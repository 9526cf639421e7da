# One test executable; its files mirror the library's layers. Each TEST_CASE is a ctest test whose
# labels are its Catch2 tags, so `ctest -L paper` runs the paper's numbers.
set(SALTATION_TEST_SOURCES
  core/catch_main.cpp core/test_files.cpp core/test_progress.cpp
  numerics/test_ar1_exit.cpp numerics/test_histogram.cpp numerics/test_integrator.cpp numerics/test_lane_math.cpp numerics/test_lane_stepper.cpp numerics/test_atan2.cpp numerics/test_random.cpp
  physics/test_bed.cpp physics/test_bed_row.cpp physics/test_collision.cpp physics/test_flow_forces.cpp physics/test_paper_numbers.cpp physics/test_landing.cpp physics/test_turbulence.cpp physics/test_turbulence_profiles.cpp
  config/test_scene.cpp config/test_schema.cpp config/test_magnitudes.cpp config/test_fuzz_inputs.cpp
  flight/test_flight.cpp flight/test_turbulent_flight.cpp flight/test_turbulent_lanes.cpp flight/test_bed_contact.cpp flight/test_flight_interrupt.cpp flight/test_events.cpp flight/test_takeoff_step.cpp
  ensemble/test_ensemble.cpp ensemble/test_entrainment.cpp ensemble/test_study.cpp ensemble/test_warnings.cpp ensemble/test_landing_ensemble.cpp ensemble/test_lanes.cpp ensemble/test_rolling.cpp
  io/test_hdf5_io.cpp
  stress/test_stress.cpp
  cli/test_cli_check.cpp cli/test_cli_magnitudes.cpp cli/test_cli_run.cpp cli/test_cli_sweeps.cpp cli/test_cli_splash.cpp cli/test_cli_study.cpp
  regression/test_regression.cpp)
add_executable(saltation_tests ${SALTATION_TEST_SOURCES})
target_link_libraries(saltation_tests PRIVATE saltation_io Catch2::Catch2)
target_compile_definitions(saltation_tests PRIVATE
  SALTATION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SALTATION_VERSION="${PROJECT_VERSION}"
  SALTATION_CLI="$<TARGET_FILE:saltation>")
add_dependencies(saltation_tests saltation)

include(Catch)
catch_discover_tests(saltation_tests PROPERTIES TIMEOUT 600)  # a hang is a failure
set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/saltation_tests_labels.cmake)
add_custom_command(TARGET saltation_tests POST_BUILD
  COMMAND ${CMAKE_COMMAND} -DTEST_EXECUTABLE=$<TARGET_FILE:saltation_tests> -DOUTPUT=${labels_file}
          -P ${PROJECT_SOURCE_DIR}/cmake/CatchTagLabels.cmake
  VERBATIM)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})

# The layering itself: a physics file may include the layers below (compiles) but not above (fails).
foreach(probe downward upward)
  add_library(layering_${probe} OBJECT EXCLUDE_FROM_ALL layering/${probe}_include.cpp)
  target_link_libraries(layering_${probe} PRIVATE saltation_physics)
  add_test(NAME layering_${probe}_include
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layering_${probe})
  set_tests_properties(layering_${probe}_include PROPERTIES LABELS layering RUN_SERIAL TRUE)
endforeach()
set_tests_properties(layering_upward_include PROPERTIES
  PASS_REGULAR_EXPRESSION "saltation/flight/model.hpp: No such file or directory")

# The feature matrix (tests/regression/scenes) byte-identical across lane widths, threads and ranks.
add_test(NAME identity_matrix
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_identity.sh $<TARGET_FILE:saltation>
                 ${CMAKE_CURRENT_SOURCE_DIR}/regression/scenes $<$<BOOL:${SALTATION_MPI}>:${MPIEXEC_EXECUTABLE}>)
set_tests_properties(identity_matrix PROPERTIES LABELS "identity;cli;lanes" TIMEOUT 600)
if(SALTATION_SANITIZE AND NOT SALTATION_SANITIZE_ALL_WIDTHS)
  # The instrumented widths, one thread (threads and ranks are checked in the Release build; scripts/test.sh runs
  # it there only).
  set_tests_properties(identity_matrix PROPERTIES ENVIRONMENT "IDENTITY_WIDTHS=1 8;IDENTITY_THREADS=1")
else()
  # The engine's AVX units define no weak symbol with AVX code outside their namespace (scripts/check_isa_symbols.py).
  add_test(NAME isa_symbols COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_isa_symbols.py ${CMAKE_BINARY_DIR})
  set_tests_properties(isa_symbols PROPERTIES LABELS "layering;isa")
endif()

# The documentation: relative links resolve, the README's length, sentence length, the figure loop
# (scripts/check_docs.py).
add_test(NAME docs_links COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_docs.py ${PROJECT_SOURCE_DIR})
set_tests_properties(docs_links PROPERTIES LABELS "docs")

# MPI runs through mpirun (tests/cli/test_mpi.sh): byte-identical files for 1-3 ranks, a failing rank, signals.
if(SALTATION_MPI)
  foreach(mpi_case identity failure interrupt sweep)
    add_test(NAME mpi_${mpi_case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_mpi.sh $<TARGET_FILE:saltation> ${MPIEXEC_EXECUTABLE}
                     ${PROJECT_SOURCE_DIR}/experiments/default.toml ${mpi_case})
    set_tests_properties(mpi_${mpi_case} PROPERTIES LABELS "mpi;cli" RUN_SERIAL TRUE TIMEOUT 300)
  endforeach()
endif()
