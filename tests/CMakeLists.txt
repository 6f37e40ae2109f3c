find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB TOPOMATCH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(topomatch_tests ${TOPOMATCH_TEST_SOURCES})
target_link_libraries(topomatch_tests PRIVATE topomatch_eval topomatch_static GTest::gtest_main topomatch_sanitize)
target_compile_options(topomatch_tests PRIVATE -Wall -Wextra)
if(TOPOMATCH_WITH_ASSIMP)
  # test_assimp_format.cpp writes its glTF and FBX files with Assimp's own exporter.
  target_link_libraries(topomatch_tests PRIVATE assimp::assimp)
  target_compile_definitions(topomatch_tests PRIVATE TOPOMATCH_TEST_ASSIMP)
endif()
target_compile_definitions(topomatch_tests PRIVATE
  TOPOMATCH_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
# A per-test limit, so that a hang (the quadratic weld of issue 20 took minutes) fails the test
# instead of waiting for CI's own limit; 20 minutes is far above any test's time under ASan.
gtest_discover_tests(topomatch_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "TOPOMATCH_DATA_CACHE=${PROJECT_BINARY_DIR}/data" TIMEOUT 1200)
