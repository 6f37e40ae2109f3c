add_executable(topomatch_cli topomatch.cpp)
set_target_properties(topomatch_cli PROPERTIES OUTPUT_NAME topomatch)
target_link_libraries(topomatch_cli PRIVATE topomatch_static)
target_compile_options(topomatch_cli PRIVATE -Wall -Wextra)
