cmake_minimum_required(VERSION 3.20)
project(qpole VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Portable by default: everything is compiled for baseline x86-64 (or the
# target's baseline), so every CPU runs the same machine code, except the NN
# kernels (src/nn/kernels/), which are built for AVX-512, AVX2+FMA and
# baseline and chosen at run time; all of them give the same bits
# (src/nn/dense_kernel.h). QPOLE_NATIVE=ON compiles everything for the
# building CPU instead: Eigen and the compiler then vectorise by that CPU's
# width, and outputs may differ from the portable build's.
option(QPOLE_NATIVE "Compile with -march=native (not portable; see above)" OFF)
option(QPOLE_BUILD_TESTS "Build the test suite" ON)
option(QPOLE_BUILD_BENCH "Build the Google Benchmark programs" ON)
# libFuzzer binaries instead of the test suite (clang; scripts/fuzz.sh).
option(QPOLE_FUZZ "Build the fuzz targets with libFuzzer" OFF)

add_compile_options(-Wall -Wextra)
# GCC 12 reports a false -Wrestrict in std::string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(QPOLE_NATIVE)
  add_compile_options(-march=native)
endif()
# Never fuse multiply-adds anywhere: the physics must match Gymnasium bit for
# bit, and unfused arithmetic keeps every other result independent of how the
# compiler schedules code.
add_compile_options(-ffp-contract=off)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# toml++ header-only (no libtomlplusplus of the target needed) for cross
# builds (cmake/aarch64-linux-gnu.cmake); Debian's shared library otherwise.
option(QPOLE_TOMLPP_HEADER_ONLY "Use toml++ header-only instead of libtomlplusplus" OFF)
if(QPOLE_TOMLPP_HEADER_ONLY)
  find_path(QPOLE_TOMLPP_INCLUDE_DIR toml++/toml.h REQUIRED)
  add_library(PkgConfig::TOMLPP INTERFACE IMPORTED)
  target_include_directories(PkgConfig::TOMLPP INTERFACE ${QPOLE_TOMLPP_INCLUDE_DIR})
  target_compile_definitions(PkgConfig::TOMLPP INTERFACE TOML_HEADER_ONLY=1)
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
endif()
find_package(Threads REQUIRED)
# The Python module (python/) links the static libraries into a shared
# object, so every library is position-independent.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

if(QPOLE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# qpole_test(NAME SOURCES... LIBS libs...): one GoogleTest binary, its tests
# registered with CTest one by one.
function(qpole_test name)
  if(NOT QPOLE_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    QPOLE_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    QPOLE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

include_directories(${PROJECT_SOURCE_DIR}/src)

# Every qpole library adds itself here; benchmarks and the CLI link this.
add_library(qpole_all INTERFACE)

add_subdirectory(src/core)
add_subdirectory(src/config)
add_subdirectory(src/env)
add_subdirectory(src/rl)
add_subdirectory(src/render)
add_subdirectory(src/plot)
add_subdirectory(src/tabular)
add_subdirectory(src/nn)
add_subdirectory(src/replay)
add_subdirectory(src/agents)
add_subdirectory(src/stats)
add_subdirectory(src/run)
add_subdirectory(src/studies)
add_subdirectory(src/tuning)
add_subdirectory(src/verdicts)
add_subdirectory(src/report)
add_subdirectory(src/jobs)
add_subdirectory(src/cli)
if(QPOLE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
add_subdirectory(tests)
add_subdirectory(python)
add_subdirectory(fuzz)
