cmake_minimum_required(VERSION 3.18)
project(saltation VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SALTATION_BUILD_TESTS "Build the Catch2 test suite" ON)
option(SALTATION_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Dependencies)

add_compile_options(-Wall -Wextra)
if(SALTATION_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

file(GLOB SALTATION_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(saltation_core STATIC ${SALTATION_CORE_SOURCES})
target_include_directories(saltation_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(saltation_core SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(saltation_core PUBLIC Eigen3::Eigen Boost::boost OpenMP::OpenMP_CXX
                      tomlplusplus::tomlplusplus ${HDF5_C_LIBRARIES})
target_compile_definitions(saltation_core PUBLIC SALTATION_VERSION="${PROJECT_VERSION}")

# The CLI: src/main.cpp and src/cli/*.cpp only parse arguments and call the library.
file(GLOB SALTATION_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(saltation ${SALTATION_CLI_SOURCES})
target_link_libraries(saltation PRIVATE saltation_core CLI11::CLI11)

file(GLOB SALTATION_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
foreach(bench_src ${SALTATION_BENCH_SOURCES})
  get_filename_component(bench_name ${bench_src} NAME_WE)
  add_executable(${bench_name} ${bench_src})
  target_link_libraries(${bench_name} PRIVATE saltation_core)
endforeach()

if(SALTATION_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
