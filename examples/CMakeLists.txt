add_executable(topomatch_cli topomatch.cpp cli_index.cpp)
set_target_properties(topomatch_cli PROPERTIES OUTPUT_NAME topomatch)
target_link_libraries(topomatch_cli PRIVATE topomatch_static topomatch_sanitize)
target_compile_options(topomatch_cli PRIVATE -Wall -Wextra)
if(TOPOMATCH_INSTALL)
  install(TARGETS topomatch_cli)  # to the GNU bin directory
endif()

# The C embedding example, against the shared library as a host links it; a test under ctest, so
# the sanitizer build runs it with leak detection.
add_executable(topomatch_embed embed.c)
target_link_libraries(topomatch_embed PRIVATE topomatch topomatch_sanitize)
set_target_properties(topomatch_embed PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(topomatch_embed PRIVATE -Wall -Wextra -Wpedantic)
if(TOPOMATCH_BUILD_TESTS)
  enable_testing()  # this directory is added before the top level enables testing
  add_test(NAME example_embed COMMAND topomatch_embed)
  # Every command with --json, parsed; error objects and exit codes (tests/cli/cli_json.sh).
  add_test(NAME cli_json COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/cli_json.sh $<TARGET_FILE:topomatch_cli>)
  set_tests_properties(cli_json PROPERTIES TIMEOUT 900)
endif()
