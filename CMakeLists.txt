cmake_minimum_required(VERSION 3.25)
project(esv VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ESV_WERROR "Treat warnings as errors" OFF)
option(ESV_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ESV_BUILD_TESTS "Build the Catch2 tests" ON)
option(ESV_BUILD_BENCH "Build the Google Benchmark suite" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Random123 REQUIRED)

# Distributed campaigns (`mpirun -np N esv run FILE`): optional, on by default when MPI is found.
# OFF builds exactly as without it. Only the commands link MPI (engine/cli/mpi_*.cpp and the
# distributed frame engine/dist/mpi_*.cpp, built into esv_cli).
set(MPI_CXX_SKIP_MPICXX ON)  # C API only: no deprecated C++ bindings header
find_package(MPI QUIET COMPONENTS CXX)
option(ESV_WITH_MPI "Distributed campaigns on MPI (esv run under mpirun/srun)" ${MPI_CXX_FOUND})
if(ESV_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()

# Fuzzing (tests/fuzz/README.md): a clang build of the campaign reader and what resolves a
# campaign (core, io, bounds, the loop spec) with libFuzzer; nothing else is built then.
option(ESV_FUZZ "Build only the libFuzzer target of the campaign reader (needs clang)" OFF)
if(ESV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ESV_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
  endif()
  file(GLOB ESV_FUZZ_SOURCES CONFIGURE_DEPENDS engine/core/*.cpp engine/io/*.cpp engine/bounds/*.cpp
       engine/results/row_set_identity.cpp)
  list(APPEND ESV_FUZZ_SOURCES engine/sim/loop_spec.cpp tests/fuzz/fuzz_campaign_reader.cpp)
  add_executable(esv_fuzz_campaign_reader ${ESV_FUZZ_SOURCES})
  target_include_directories(esv_fuzz_campaign_reader PRIVATE engine ${CMAKE_BINARY_DIR}/generated)
  configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/esv_version.h @ONLY)
  target_compile_options(esv_fuzz_campaign_reader PRIVATE -fsanitize=fuzzer,address,undefined
                         -fno-sanitize-recover=undefined)
  target_link_options(esv_fuzz_campaign_reader PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(esv_fuzz_campaign_reader PRIVATE Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json
                        tomlplusplus::tomlplusplus)
  enable_testing()
  add_test(NAME fuzz.campaign_reader
           COMMAND bash -c "mkdir -p corpus && cp -n ${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/corpus/* corpus/ && \
                   $<TARGET_FILE:esv_fuzz_campaign_reader> -max_total_time=$\{FUZZ_SECONDS:-120\} -timeout=10 \
                   -rss_limit_mb=2048 -print_final_stats=1 corpus"
           WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(fuzz.campaign_reader PROPERTIES LABELS fuzz TIMEOUT 7200)
  return()
endif()

add_library(esv_warnings INTERFACE)
# -Wno-psabi: GCC notes an ABI change for 64-byte vector arguments of the inline lane helpers
# (engine/sim/batched_lanes.h); they never cross a library boundary.
target_compile_options(esv_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-psabi)
if(ESV_WERROR)
  target_compile_options(esv_warnings INTERFACE -Werror)
endif()
if(ESV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# The Python module `esv` (python/): the engine and the commands under pybind11, importable with
# PYTHONPATH=build/<preset>/python. It links the engine into a shared object, so the engine is
# position-independent; -fno-semantic-interposition keeps the inlining of a non-PIC build.
if(EXISTS /usr/bin/python3 AND NOT DEFINED Python_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3)  # Debian's, whose numpy/pandas/pytest the module uses
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
option(ESV_BUILD_PYTHON "The Python module (needs pybind11-dev and python3-dev)" ${pybind11_FOUND})
if(ESV_BUILD_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

# The engine: everything under engine/ except the command-line front end.
file(GLOB_RECURSE ESV_ENGINE_SOURCES CONFIGURE_DEPENDS engine/*.cpp)
list(FILTER ESV_ENGINE_SOURCES EXCLUDE REGEX "/engine/cli/")
list(FILTER ESV_ENGINE_SOURCES EXCLUDE REGEX "/engine/dist/mpi_[^/]*\\.cpp$")  # in esv_cli, with MPI
add_library(esv_engine STATIC ${ESV_ENGINE_SOURCES})
# The 8-lane check kernel (engine/sim/simd/kernel_generic8.cpp): its speed does not matter, its
# build time does (-O1 after the release -O3).
set_source_files_properties(engine/sim/simd/kernel_generic8.cpp PROPERTIES COMPILE_OPTIONS "-O1")
target_include_directories(esv_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/engine)
target_link_libraries(esv_engine
  PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json Random123::Random123 OpenMP::OpenMP_CXX
  PRIVATE tomlplusplus::tomlplusplus esv_warnings)
# The source folder (for campaigns/ and scripts/) comes from one generated header that only the files
# using it include, so that every other object is the same whatever folder the tree is checked out
# in (a compiler cache then serves one build of each file to every checkout).
configure_file(cmake/source_dir.h.in ${CMAKE_BINARY_DIR}/generated/esv_source_dir.h @ONLY)
configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/esv_version.h @ONLY)
target_include_directories(esv_engine PUBLIC ${CMAKE_BINARY_DIR}/generated)

file(GLOB ESV_CLI_SOURCES CONFIGURE_DEPENDS engine/cli/*.cpp)
list(FILTER ESV_CLI_SOURCES EXCLUDE REGEX "/engine/cli/main\\.cpp$")
if(ESV_WITH_MPI)
  file(GLOB ESV_DIST_MPI_SOURCES CONFIGURE_DEPENDS engine/dist/mpi_*.cpp)
  list(APPEND ESV_CLI_SOURCES ${ESV_DIST_MPI_SOURCES})
else()
  list(FILTER ESV_CLI_SOURCES EXCLUDE REGEX "/engine/cli/mpi_[^/]*\\.cpp$")
endif()
# The commands (cli_app.h): linked by the esv executable and by the Python module.
add_library(esv_cli STATIC ${ESV_CLI_SOURCES})
target_link_libraries(esv_cli PUBLIC esv_engine CLI11::CLI11 PRIVATE esv_warnings)
add_executable(esv engine/cli/main.cpp)
target_link_libraries(esv PRIVATE esv_cli esv_warnings)
# CLI11 (header only) is most of each command file's compile time: precompiled once for them. Not
# under a compiler launcher such as ccache, which cannot cache a file built with a precompiled
# header by default.
if(NOT CMAKE_CXX_COMPILER_LAUNCHER)
  target_precompile_headers(esv_cli PRIVATE <CLI/CLI.hpp>)
endif()
if(ESV_WITH_MPI)
  target_link_libraries(esv_cli PUBLIC MPI::MPI_CXX)
  target_compile_definitions(esv_cli PRIVATE ESV_WITH_MPI)
endif()

if(ESV_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(ESV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ESV_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
