find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB TOPOMATCH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(topomatch_tests ${TOPOMATCH_TEST_SOURCES})
target_link_libraries(topomatch_tests PRIVATE topomatch_static GTest::gtest_main)
target_compile_options(topomatch_tests PRIVATE -Wall -Wextra)
target_compile_definitions(topomatch_tests PRIVATE
  TOPOMATCH_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
gtest_discover_tests(topomatch_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "TOPOMATCH_DATA_CACHE=${PROJECT_BINARY_DIR}/data")
