cmake_minimum_required(VERSION 3.16)
project(topomatch VERSION 0.6.0 LANGUAGES C CXX)

# Built on its own, or embedded in a host's build (add_subdirectory, FetchContent). Embedded, it
# builds the libraries only, leaves the host's build type, flags and install alone, and gives the
# same target names as the installed package (topomatch::topomatch, topomatch::topomatch_static),
# as fmt and spdlog do. PROJECT_IS_TOP_LEVEL is CMake >= 3.21; the same test before it.
if(CMAKE_VERSION VERSION_LESS 3.21)
  string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" TOPOMATCH_IS_TOP_LEVEL)
else()
  set(TOPOMATCH_IS_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
endif()

# Directory-scoped: these reach topomatch's own targets, not the host's.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(TOPOMATCH_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TOPOMATCH_BUILD_TESTS "Build the GoogleTest suites" ${TOPOMATCH_IS_TOP_LEVEL})
option(TOPOMATCH_BUILD_BENCH "Build the Google Benchmark programs" ${TOPOMATCH_IS_TOP_LEVEL})
option(TOPOMATCH_BUILD_TOOLS "Build the command-line tool (tools/)" ${TOPOMATCH_IS_TOP_LEVEL})
option(TOPOMATCH_BUILD_EXAMPLES "Build the examples (examples/)" ${TOPOMATCH_IS_TOP_LEVEL})
option(TOPOMATCH_INSTALL "Install the libraries, header, CMake and pkg-config packages" ${TOPOMATCH_IS_TOP_LEVEL})
# OFF; ON = AddressSanitizer + UndefinedBehaviorSanitizer; thread = ThreadSanitizer.
set(TOPOMATCH_SANITIZE OFF CACHE STRING "Sanitizers: OFF, ON (address + undefined) or thread")
set_property(CACHE TOPOMATCH_SANITIZE PROPERTY STRINGS OFF ON thread)

# The sanitizer flags travel on this target, which every target of the project links (the library's
# objects, the shared library, tests, examples, bench), never on the directory: a host's targets
# keep their own flags. An embedding host that turns it on links topomatch_sanitize into whatever
# links topomatch::topomatch_static.
add_library(topomatch_sanitize INTERFACE)
if(TOPOMATCH_SANITIZE STREQUAL "thread")
  target_compile_options(topomatch_sanitize INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(topomatch_sanitize INTERFACE -fsanitize=thread)
elseif(TOPOMATCH_SANITIZE)
  target_compile_options(topomatch_sanitize INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(topomatch_sanitize INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

file(GLOB_RECURSE TOPOMATCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
set(TOPOMATCH_EXTRA_LIBS "")  # what both libraries link besides Eigen and threads

# All code compiled once; the shared and static libraries are made from the same objects.
add_library(topomatch_objects OBJECT ${TOPOMATCH_SOURCES})
target_include_directories(topomatch_objects
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(topomatch_objects PUBLIC Eigen3::Eigen PRIVATE topomatch_sanitize)
target_compile_options(topomatch_objects PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(topomatch_objects PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_definitions(topomatch_objects PRIVATE TOPOMATCH_BUILDING_LIBRARY)

# OBJ through tinyobjloader, linked as the system's library: Debian's libtinyobjloader-dev installs
# tinyobjloader::tinyobjloader (float) and tinyobjloader::tinyobjloader_double. obj_format.cpp reads
# doubles and both have the same symbols, so it must be the _double one (the float one would link
# and read garbage). Without it (or with TOPOMATCH_SYSTEM_TINYOBJLOADER=OFF, for a static library
# with no shared dependency) the header's implementation is compiled into obj_format.cpp.
option(TOPOMATCH_SYSTEM_TINYOBJLOADER "Link the system's tinyobjloader_double instead of compiling it in" ON)
if(TOPOMATCH_SYSTEM_TINYOBJLOADER)
  find_package(tinyobjloader CONFIG QUIET)
endif()
if(TARGET tinyobjloader::tinyobjloader_double)
  set(TOPOMATCH_TINYOBJLOADER_TARGET tinyobjloader::tinyobjloader_double)
  target_link_libraries(topomatch_objects PRIVATE tinyobjloader::tinyobjloader_double)
  list(APPEND TOPOMATCH_EXTRA_LIBS tinyobjloader::tinyobjloader_double)
else()
  set(TOPOMATCH_TINYOBJLOADER_TARGET "")
  find_path(TINYOBJLOADER_INCLUDE_DIR tiny_obj_loader.h REQUIRED)
  target_include_directories(topomatch_objects SYSTEM PRIVATE ${TINYOBJLOADER_INCLUDE_DIR})
  target_compile_definitions(topomatch_objects PRIVATE TOPOMATCH_BUNDLED_TINYOBJLOADER)
  if(TOPOMATCH_SYSTEM_TINYOBJLOADER)
    message(STATUS "tinyobjloader's CMake package (tinyobjloader::tinyobjloader_double) not found: "
      "its implementation is compiled in")
  endif()
endif()

# The index's centroid prefilter in FLANN's kd-tree (header-only use: FLANN's templates and lz4,
# none of the HDF5/MPI that Debian's pkg-config line names). Off by default: bench_index measures it
# against the built-in scan (docs/BENCHMARKS.md, "FLANN as the BDLA index's prefilter").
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

# Both libraries by default, as the bindings, the examples and the package expect: `topomatch`
# (shared, the stable C ABI) and `topomatch_static` (the same objects, file libtopomatch.a).
# BUILD_SHARED_LIBS=ON changes nothing; BUILD_SHARED_LIBS=OFF (a host linking everything
# statically) builds no shared library, and `topomatch` and topomatch::topomatch name the static
# one (the installed package then makes topomatch::topomatch an alias of topomatch::topomatch_static).
if(DEFINED BUILD_SHARED_LIBS AND NOT BUILD_SHARED_LIBS)
  set(TOPOMATCH_BUILD_SHARED OFF)
else()
  set(TOPOMATCH_BUILD_SHARED ON)
endif()

add_library(topomatch_static STATIC $<TARGET_OBJECTS:topomatch_objects>)
target_include_directories(topomatch_static PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
  $<INSTALL_INTERFACE:include>)
# The dependencies are link-only: a host gets none of their flags (tinyobjloader's double define).
target_link_libraries(topomatch_static PUBLIC Eigen3::Eigen Threads::Threads PRIVATE ${TOPOMATCH_EXTRA_LIBS})
set_target_properties(topomatch_static PROPERTIES OUTPUT_NAME topomatch)
add_library(topomatch::topomatch_static ALIAS topomatch_static)

if(TOPOMATCH_BUILD_SHARED)
  add_library(topomatch SHARED $<TARGET_OBJECTS:topomatch_objects>)
  target_include_directories(topomatch PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
  set_target_properties(topomatch PROPERTIES
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  target_link_options(topomatch PRIVATE
    -Wl,--version-script=${PROJECT_SOURCE_DIR}/src/topomatch.map -Wl,--no-undefined)
  set_property(TARGET topomatch APPEND PROPERTY LINK_DEPENDS ${PROJECT_SOURCE_DIR}/src/topomatch.map)
  target_link_libraries(topomatch PRIVATE ${TOPOMATCH_EXTRA_LIBS} Threads::Threads topomatch_sanitize)
  add_library(topomatch::topomatch ALIAS topomatch)
else()
  add_library(topomatch ALIAS topomatch_static)
  add_library(topomatch::topomatch ALIAS topomatch_static)
endif()

# tools/ (the CLI and topomatch_eval) comes first: tests and bench link topomatch_eval.
if(TOPOMATCH_BUILD_TOOLS OR TOPOMATCH_BUILD_TESTS OR TOPOMATCH_BUILD_BENCH)
  add_subdirectory(tools)
endif()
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
# An embedded copy installs nothing unless the host sets TOPOMATCH_INSTALL.
if(TOPOMATCH_INSTALL)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  include(${PROJECT_SOURCE_DIR}/cmake/TopomatchPkgConfig.cmake)
  set(TOPOMATCH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/topomatch)
  set(TOPOMATCH_INSTALLED_LIBRARIES topomatch_static)
  if(TOPOMATCH_BUILD_SHARED)
    list(PREPEND TOPOMATCH_INSTALLED_LIBRARIES topomatch)
  endif()
  install(TARGETS ${TOPOMATCH_INSTALLED_LIBRARIES} EXPORT topomatchTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(FILES ${PROJECT_SOURCE_DIR}/include/topomatch.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT topomatchTargets NAMESPACE topomatch:: DESTINATION ${TOPOMATCH_CMAKE_DIR})
  # The static target names these imported targets in its (link-only) interface.
  set(TOPOMATCH_CONFIG_DEPENDENCIES "")
  if(TOPOMATCH_TINYOBJLOADER_TARGET)
    string(APPEND TOPOMATCH_CONFIG_DEPENDENCIES "find_dependency(tinyobjloader CONFIG)\n")
  endif()
  if(TOPOMATCH_WITH_ASSIMP)
    string(APPEND TOPOMATCH_CONFIG_DEPENDENCIES "find_dependency(assimp CONFIG)\n")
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
  # What a static link needs besides libtopomatch.a (pkg-config --static): the dependencies, threads
  # as CMake's FindThreads links them (nothing with glibc >= 2.34) and the C++ runtime.
  topomatch_link_flags(TOPOMATCH_PC_PRIVATE_LIBS ${TOPOMATCH_EXTRA_LIBS} ${CMAKE_THREAD_LIBS_INIT})
  topomatch_cxx_runtime_link_flags(TOPOMATCH_PC_RUNTIME_LIBS)
  list(APPEND TOPOMATCH_PC_PRIVATE_LIBS ${TOPOMATCH_PC_RUNTIME_LIBS})
  list(JOIN TOPOMATCH_PC_PRIVATE_LIBS " " TOPOMATCH_PC_PRIVATE_LIBS)
  # Without the shared library, -ltopomatch is the static one even without --static.
  if(TOPOMATCH_BUILD_SHARED)
    set(TOPOMATCH_PC_LIBS "-L\${libdir} -ltopomatch")
  else()
    set(TOPOMATCH_PC_LIBS "-L\${libdir} -ltopomatch ${TOPOMATCH_PC_PRIVATE_LIBS}")
    set(TOPOMATCH_PC_PRIVATE_LIBS "")
  endif()
  configure_file(${PROJECT_SOURCE_DIR}/cmake/topomatch.pc.in ${PROJECT_BINARY_DIR}/topomatch.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/topomatch.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
  # The Python binding (pure ctypes), beside the library it loads: <libdir>/python3/dist-packages.
  option(TOPOMATCH_INSTALL_PYTHON "Install the Python binding with the library" ${TOPOMATCH_BUILD_SHARED})
  if(TOPOMATCH_INSTALL_PYTHON)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/bindings/python/topomatch
      DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages PATTERN __pycache__ EXCLUDE)
  endif()
endif()
