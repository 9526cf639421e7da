add_library(catch_main OBJECT catch_main.cpp)
target_link_libraries(catch_main PUBLIC Catch2::Catch2)

file(GLOB SALTATION_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(saltation_tests ${SALTATION_TEST_SOURCES} $<TARGET_OBJECTS:catch_main>)
target_link_libraries(saltation_tests PRIVATE saltation_core Catch2::Catch2)
target_compile_definitions(saltation_tests PRIVATE
  SALTATION_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SALTATION_CLI="$<TARGET_FILE:saltation>")
add_dependencies(saltation_tests saltation)

include(Catch)
catch_discover_tests(saltation_tests)
