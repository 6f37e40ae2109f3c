cmake_minimum_required(VERSION 3.16)
project(topomatch VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TOPOMATCH_BUILD_TESTS "Build the GoogleTest suites" ON)
option(TOPOMATCH_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(TOPOMATCH_BUILD_EXAMPLES "Build the command-line tool and examples" ON)
option(TOPOMATCH_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

if(TOPOMATCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_path(TINYOBJLOADER_INCLUDE_DIR tiny_obj_loader.h REQUIRED)

file(GLOB_RECURSE TOPOMATCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)

# All code compiled once; the shared and static libraries are made from the same objects.
add_library(topomatch_objects OBJECT ${TOPOMATCH_SOURCES})
target_include_directories(topomatch_objects
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src ${TINYOBJLOADER_INCLUDE_DIR})
target_link_libraries(topomatch_objects PUBLIC Eigen3::Eigen)
target_compile_options(topomatch_objects PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(topomatch_objects PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(topomatch_objects PRIVATE TOPOMATCH_BUILDING_LIBRARY)

add_library(topomatch SHARED $<TARGET_OBJECTS:topomatch_objects>)
target_include_directories(topomatch PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(topomatch PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_options(topomatch PRIVATE
  -Wl,--version-script=${PROJECT_SOURCE_DIR}/src/topomatch.map -Wl,--no-undefined)
set_property(TARGET topomatch APPEND PROPERTY LINK_DEPENDS ${PROJECT_SOURCE_DIR}/src/topomatch.map)

add_library(topomatch_static STATIC $<TARGET_OBJECTS:topomatch_objects>)
target_include_directories(topomatch_static PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(topomatch_static PUBLIC Eigen3::Eigen)
set_target_properties(topomatch_static PROPERTIES OUTPUT_NAME topomatch)

if(TOPOMATCH_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(TOPOMATCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TOPOMATCH_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is not built")
  endif()
endif()
