cmake_minimum_required(VERSION 3.16)
project(topomatch VERSION 0.4.0 LANGUAGES C CXX)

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
# OFF; ON = AddressSanitizer + UndefinedBehaviorSanitizer; thread = ThreadSanitizer.
set(TOPOMATCH_SANITIZE OFF CACHE STRING "Sanitizers: OFF, ON (address + undefined) or thread")
set_property(CACHE TOPOMATCH_SANITIZE PROPERTY STRINGS OFF ON thread)

if(TOPOMATCH_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(TOPOMATCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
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

# The index's centroid prefilter in FLANN's kd-tree (header-only use: FLANN's templates and lz4,
# none of the HDF5/MPI that Debian's pkg-config line names). Off by default: bench_index measures it
# against the built-in scan (README, "The metric index").
option(TOPOMATCH_WITH_FLANN "Keep the index's centroid prefilter in FLANN (libflann-dev)" OFF)
if(TOPOMATCH_WITH_FLANN)
  find_path(FLANN_INCLUDE_DIR flann/flann.hpp REQUIRED)
  find_library(LZ4_LIBRARY lz4 REQUIRED)
  target_include_directories(topomatch_objects SYSTEM PRIVATE ${FLANN_INCLUDE_DIR})
  target_compile_definitions(topomatch_objects PRIVATE TOPOMATCH_HAVE_FLANN)
  list(APPEND TOPOMATCH_EXTRA_LIBS ${LZ4_LIBRARY})
endif()

# glTF, FBX, COLLADA, 3DS ... through Assimp (Debian's libassimp-dev): on when it is found.
find_package(assimp CONFIG QUIET)
option(TOPOMATCH_WITH_ASSIMP "Read the formats Assimp reads (src/io/assimp_format.h)" ${assimp_FOUND})
if(TOPOMATCH_WITH_ASSIMP)
  find_package(assimp CONFIG REQUIRED)
  target_link_libraries(topomatch_objects PRIVATE assimp::assimp)
  target_compile_definitions(topomatch_objects PRIVATE TOPOMATCH_HAVE_ASSIMP)
  list(APPEND TOPOMATCH_EXTRA_LIBS assimp::assimp)
endif()

add_library(topomatch SHARED $<TARGET_OBJECTS:topomatch_objects>)
target_include_directories(topomatch PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
set_target_properties(topomatch PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_link_options(topomatch PRIVATE
  -Wl,--version-script=${PROJECT_SOURCE_DIR}/src/topomatch.map -Wl,--no-undefined)
set_property(TARGET topomatch APPEND PROPERTY LINK_DEPENDS ${PROJECT_SOURCE_DIR}/src/topomatch.map)
target_link_libraries(topomatch PRIVATE ${TOPOMATCH_EXTRA_LIBS} Threads::Threads)

add_library(topomatch_static STATIC $<TARGET_OBJECTS:topomatch_objects>)
target_include_directories(topomatch_static PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(topomatch_static PUBLIC Eigen3::Eigen ${TOPOMATCH_EXTRA_LIBS} Threads::Threads)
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

# ---- Install: `cmake --install BUILD --prefix P` puts the libraries, the header, a CMake package
# (find_package(topomatch CONFIG) -> topomatch::topomatch, topomatch::topomatch_static) and a
# pkg-config file under P. Both package files are relocatable: they find P from their own place.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(TOPOMATCH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/topomatch)
install(TARGETS topomatch topomatch_static EXPORT topomatchTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_SOURCE_DIR}/include/topomatch.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT topomatchTargets NAMESPACE topomatch:: DESTINATION ${TOPOMATCH_CMAKE_DIR})
# The static target names assimp::assimp in its interface when built with Assimp.
set(TOPOMATCH_CONFIG_DEPENDENCIES "")
if(TOPOMATCH_WITH_ASSIMP)
  set(TOPOMATCH_CONFIG_DEPENDENCIES "find_dependency(assimp CONFIG)")
endif()
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/topomatchConfig.cmake.in
  ${PROJECT_BINARY_DIR}/topomatchConfig.cmake INSTALL_DESTINATION ${TOPOMATCH_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
# SOVERSION is the major version, so the package promises the same.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/topomatchConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/topomatchConfig.cmake ${PROJECT_BINARY_DIR}/topomatchConfigVersion.cmake
  DESTINATION ${TOPOMATCH_CMAKE_DIR})
file(RELATIVE_PATH TOPOMATCH_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" TOPOMATCH_PC_TO_PREFIX "${TOPOMATCH_PC_TO_PREFIX}")
# What a static link needs besides libtopomatch.a (pkg-config --static).
set(TOPOMATCH_PC_PRIVATE_LIBS "-lstdc++ -lm -pthread")
if(TOPOMATCH_WITH_FLANN)
  string(APPEND TOPOMATCH_PC_PRIVATE_LIBS " -llz4")
endif()
if(TOPOMATCH_WITH_ASSIMP)
  string(APPEND TOPOMATCH_PC_PRIVATE_LIBS " -lassimp")
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/topomatch.pc.in ${PROJECT_BINARY_DIR}/topomatch.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/topomatch.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
# The Python binding (pure ctypes), beside the library it loads: <libdir>/python3/dist-packages.
option(TOPOMATCH_INSTALL_PYTHON "Install the Python binding with the library" ON)
if(TOPOMATCH_INSTALL_PYTHON)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/bindings/python/topomatch
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages PATTERN __pycache__ EXCLUDE)
endif()
