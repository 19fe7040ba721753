find_package(Catch2 2 REQUIRED)
file(GLOB ESV_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(esv_tests main.cpp ${ESV_TEST_SOURCES})
target_link_libraries(esv_tests PRIVATE esv_engine Catch2::Catch2 esv_warnings)
add_dependencies(esv_tests esv)
# Catch2's single header is most of a test file's compile time: precompiled once for all of them
# (main.cpp, which instantiates Catch's main, excepted). Not under a compiler launcher such as
# ccache, which cannot cache a file built with a precompiled header by default.
if(NOT CMAKE_CXX_COMPILER_LAUNCHER)
  target_precompile_headers(esv_tests PRIVATE <catch2/catch.hpp>)
  set_source_files_properties(main.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
endif()
# Catch's own implementation (main.cpp) is the slowest test file to compile at -O3 (27 s; 19 s at
# -O1, 14 s at -O0); the assertions themselves are inlined in the test files, which keep -O3.
set_source_files_properties(main.cpp PROPERTIES COMPILE_OPTIONS "-O0")
# One ctest test per test file, selected by Catch's file-name tag. (catch_discover_tests breaks on
# test names with '[' or ';', silently running nothing; "-w NoTests" makes an empty match fail.)
foreach(source ${ESV_TEST_SOURCES})
  get_filename_component(stem ${source} NAME_WE)
  add_test(NAME unit.${stem} COMMAND esv_tests "-#" "[#${stem}]" -w NoTests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
# Every batched implementation built in, forced by ESV_KERNEL (tests/kernel_forced.sh; skipped
# where the CPU cannot run it): the lane-vs-scalar tests, the batched evaluator, and
# `esv run`'s bitwise reproducibility over thread counts. (The plain unit.test_sim_batched and
# unit.test_mc_batched_checks already loop over every implementation the CPU runs.) generic8,
# AVX-512's 8 lanes in baseline code (engine/sim/simd/kernel_generic8.cpp), runs everywhere:
# the 8-lane logic is tested on CPUs without AVX-512. It is ~7x slower than sse2, so its
# evaluator test leaves out the 1-vs-2-thread campaign case (18 s there), which its run_threads
# test covers.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set(ESV_KERNELS avx512 avx2 sse2 generic8)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64")
  set(ESV_KERNELS neon generic8)
else()
  set(ESV_KERNELS generic8)
endif()
foreach(kernel ${ESV_KERNELS})
  foreach(stem test_sim_batched test_mc_batch)
    set(spec "[#${stem}]")
    if(kernel STREQUAL "generic8" AND stem STREQUAL "test_mc_batch")
      set(spec "[#${stem}]~run_campaign_chunked*")
    endif()
    add_test(NAME kernel.${kernel}.${stem}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/kernel_forced.sh ${kernel} $<TARGET_FILE:esv>
                     $<TARGET_FILE:esv_tests> "-#" "${spec}" -w NoTests
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(kernel.${kernel}.${stem} PROPERTIES
                         SKIP_REGULAR_EXPRESSION "not supported by this CPU")
  endforeach()
  add_test(NAME kernel.${kernel}.run_threads
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/kernel_forced.sh ${kernel} $<TARGET_FILE:esv>
                   bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_threads.sh $<TARGET_FILE:esv>
                   ${PROJECT_SOURCE_DIR}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(kernel.${kernel}.run_threads PROPERTIES
                       SKIP_REGULAR_EXPRESSION "not supported by this CPU")
endforeach()
# The kernel bodies stay in their own objects, sharing no wide-ISA inline function (nm). A
# property of the optimised build, which inlines those helpers: the sanitizer build (-O2 -g with
# instrumentation) keeps out-of-line weak copies of Eigen helpers and typeinfo in the kernel
# objects, so there the check does not apply (README "Sanitizers").
if(NOT ESV_SANITIZE)
  add_test(NAME kernel.objects COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/kernel_objects.sh
           $<TARGET_FILE:esv_engine> WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
# Script-level tests (CLI end to end) live in tests/cli/*.sh; each is one ctest test.
file(GLOB ESV_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${ESV_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:esv> ${PROJECT_SOURCE_DIR}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
# Conservatism regression: one ctest test per CI campaign, `esv regress` against the
# committed results/baselines/<name>.json (campaigns/ci/README.md).
file(GLOB ESV_CI_CAMPAIGNS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/campaigns/ci/*.toml)
foreach(campaign ${ESV_CI_CAMPAIGNS})
  get_filename_component(name ${campaign} NAME_WE)
  add_test(NAME regress.${name}
           COMMAND esv regress --campaigns ${campaign} --baselines ${PROJECT_SOURCE_DIR}/results/baselines
                   --out ${CMAKE_BINARY_DIR}/regress --threads 2
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
if(ESV_SANITIZE)
  # GCC 12 with -fsanitize reports a false -Wmaybe-uninitialized inside <regex> (used by Catch2).
  target_compile_options(esv_tests PRIVATE -Wno-maybe-uninitialized)
endif()
# The Python module (python/): its pytest suite, and examples/quickstart.py writing its figure.
if(ESV_BUILD_PYTHON)
  set(ESV_PYTHON_ENV "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "ESV_BINARY=$<TARGET_FILE:esv>")
  add_test(NAME python.pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME python.quickstart
           COMMAND bash -c "d=$(mktemp -d) && ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/quickstart.py $d/quickstart.png && test -s $d/quickstart.png && rm -rf $d"
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.pytest python.quickstart PROPERTIES ENVIRONMENT "${ESV_PYTHON_ENV}")
endif()
