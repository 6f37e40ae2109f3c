# The command-line tool and what only it (and the tuning tools and tests) uses. None of this is in
# the libraries: `topomatch_eval` (the retrieval metrics, re-ranking, plots and the HTML report)
# is a static library of its own that the CLI, bench/ and tests/ link.
file(GLOB TOPOMATCH_EVAL_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/eval/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp)
add_library(topomatch_eval STATIC ${TOPOMATCH_EVAL_SOURCES})
target_include_directories(topomatch_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(topomatch_eval PUBLIC topomatch_static PRIVATE topomatch_sanitize)
target_compile_options(topomatch_eval PRIVATE -Wall -Wextra -Wpedantic)

# The CLI: one file per command (tools/cli), on the C ABI and topomatch_eval.
if(NOT TOPOMATCH_BUILD_TOOLS)
  return()
endif()
file(GLOB TOPOMATCH_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(topomatch_cli ${TOPOMATCH_CLI_SOURCES})
set_target_properties(topomatch_cli PROPERTIES OUTPUT_NAME topomatch)
target_link_libraries(topomatch_cli PRIVATE topomatch_eval topomatch_static topomatch_sanitize)
target_compile_options(topomatch_cli PRIVATE -Wall -Wextra)
if(TOPOMATCH_INSTALL)
  install(TARGETS topomatch_cli)  # to the GNU bin directory
endif()
if(TOPOMATCH_BUILD_TESTS)
  enable_testing()  # this directory is added before the top level enables testing
  # Every command with --json, parsed; error objects and exit codes (tests/cli/cli_json.sh).
  add_test(NAME cli_json COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/cli_json.sh $<TARGET_FILE:topomatch_cli>)
  set_tests_properties(cli_json PROPERTIES TIMEOUT 900)
  # query --html and eval --html pages opened in headless Chromium (tests/report/html_screenshot.sh);
  # skipped (exit 77) where chromium is not installed.
  add_test(NAME html_screenshot COMMAND bash ${PROJECT_SOURCE_DIR}/tests/report/html_screenshot.sh
           $<TARGET_FILE:topomatch_cli>)
  set_tests_properties(html_screenshot PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()
