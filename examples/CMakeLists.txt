# The C embedding example, against the shared library as a host links it; a test under ctest, so
# the sanitizer build runs it with leak detection.
add_executable(topomatch_embed embed.c)
target_link_libraries(topomatch_embed PRIVATE topomatch topomatch_sanitize)
set_target_properties(topomatch_embed PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(topomatch_embed PRIVATE -Wall -Wextra -Wpedantic)
if(TOPOMATCH_BUILD_TESTS)
  enable_testing()  # this directory is added before the top level enables testing
  add_test(NAME example_embed COMMAND topomatch_embed)
endif()

# The C++ host: RAII handles, a library of generated creatures in an index, a query by mesh.
add_executable(topomatch_library library.cpp)
target_link_libraries(topomatch_library PRIVATE topomatch topomatch_sanitize)
target_compile_options(topomatch_library PRIVATE -Wall -Wextra -Wpedantic)
if(TOPOMATCH_BUILD_TESTS)
  add_test(NAME example_library COMMAND topomatch_library)
endif()
