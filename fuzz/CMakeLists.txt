# libFuzzer targets, built apart from the main tree so its GCC build is untouched:
#   CC=clang-14 CXX=clang++-14 cmake -S fuzz -B build/fuzz && cmake --build build/fuzz
# (scripts/fuzz.sh and scripts/fuzz_smoke.sh do this). The library is compiled again here with
# coverage instrumentation, AddressSanitizer and UndefinedBehaviorSanitizer.
cmake_minimum_required(VERSION 3.16)
project(topomatch_fuzz LANGUAGES C CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "fuzz/ needs clang (libFuzzer): configure with CXX=clang++-14")
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

get_filename_component(TOPOMATCH_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_path(TINYOBJLOADER_INCLUDE_DIR tiny_obj_loader.h REQUIRED)

set(TOPOMATCH_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

file(GLOB_RECURSE TOPOMATCH_SOURCES CONFIGURE_DEPENDS ${TOPOMATCH_ROOT}/src/*.cpp)
add_library(topomatch_fuzzlib STATIC ${TOPOMATCH_SOURCES})
target_include_directories(topomatch_fuzzlib
  PUBLIC ${TOPOMATCH_ROOT}/include ${TOPOMATCH_ROOT}/src
  PRIVATE ${TINYOBJLOADER_INCLUDE_DIR})
target_link_libraries(topomatch_fuzzlib PUBLIC Eigen3::Eigen)
# tinyobjloader compiled in, so that fuzz_obj instruments and sanitizes its parser too (the main
# build links the system's uninstrumented libtinyobjloader_double).
target_compile_definitions(topomatch_fuzzlib PRIVATE TOPOMATCH_BUILDING_LIBRARY TOPOMATCH_BUNDLED_TINYOBJLOADER)
# libstdc++ headers give GCC size_t through <array>/<vector>, clang's view of them does not; until
# every header includes <cstddef> itself, give it to all of them.
target_compile_options(topomatch_fuzzlib PRIVATE ${TOPOMATCH_FUZZ_FLAGS} -fsanitize=fuzzer-no-link -include cstddef)
target_link_options(topomatch_fuzzlib PUBLIC -fsanitize=address,undefined)

# The seed generator is an ordinary program (no libFuzzer main).
add_executable(make_corpus make_corpus.cpp)
target_link_libraries(make_corpus PRIVATE topomatch_fuzzlib)
target_compile_options(make_corpus PRIVATE ${TOPOMATCH_FUZZ_FLAGS})

set(TOPOMATCH_FUZZ_TARGETS fuzz_obj fuzz_off fuzz_ply fuzz_stl fuzz_signature fuzz_pipeline fuzz_index)
foreach(t ${TOPOMATCH_FUZZ_TARGETS})
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE topomatch_fuzzlib)
  target_compile_options(${t} PRIVATE ${TOPOMATCH_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
