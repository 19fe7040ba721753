find_package(Catch2 2 REQUIRED)
file(GLOB ESV_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(esv_tests main.cpp ${ESV_TEST_SOURCES})
target_link_libraries(esv_tests PRIVATE esv_engine Catch2::Catch2 esv_warnings)
add_dependencies(esv_tests esv)
# One ctest test per test file, selected by Catch's file-name tag. (catch_discover_tests breaks on
# test names with '[' or ';', silently running nothing; "-w NoTests" makes an empty match fail.)
foreach(source ${ESV_TEST_SOURCES})
  get_filename_component(stem ${source} NAME_WE)
  add_test(NAME unit.${stem} COMMAND esv_tests "-#" "[#${stem}]" -w NoTests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
# Script-level tests (CLI end to end) live in tests/cli/*.sh; each is one ctest test.
file(GLOB ESV_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${ESV_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:esv> ${PROJECT_SOURCE_DIR}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
# Conservatism regression (issue 4): one ctest test per CI campaign, `esv regress` against the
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
