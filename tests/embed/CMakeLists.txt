# A host project that embeds topomatch's source tree, as a game engine or an asset tool would
# (scripts/test_embed.sh runs it):
#   cmake -S tests/embed -B DIR [-DBUILD_SHARED_LIBS=OFF -DTOPOMATCH_EMBED_STATIC_ONLY=ON]
# Configuring fails if topomatch made any target besides its libraries, registered a test, or
# changed the host's build type, flags, C++ standard or directory options; the host's C and C++
# programs link topomatch::topomatch and topomatch::topomatch_static.
cmake_minimum_required(VERSION 3.16)
project(topomatch_embed_host LANGUAGES C CXX)

get_filename_component(TOPOMATCH_EMBED_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
option(TOPOMATCH_EMBED_STATIC_ONLY "Expect no shared library (the host sets BUILD_SHARED_LIBS=OFF)" OFF)

# The host's own choices, before topomatch comes in.
set(CMAKE_CXX_STANDARD 14)
set(host_settings CMAKE_BUILD_TYPE CMAKE_C_FLAGS CMAKE_CXX_FLAGS CMAKE_CXX_STANDARD CMAKE_EXE_LINKER_FLAGS
  CMAKE_POSITION_INDEPENDENT_CODE)
foreach(v IN LISTS host_settings)
  set(before_${v} "${${v}}")
  set(before_cache_${v} "$CACHE{${v}}")
endforeach()
set(host_directory_properties COMPILE_OPTIONS COMPILE_DEFINITIONS LINK_OPTIONS INCLUDE_DIRECTORIES)
foreach(p IN LISTS host_directory_properties)
  get_directory_property(before_dir_${p} ${p})
endforeach()

add_subdirectory(${TOPOMATCH_EMBED_SOURCE_DIR} topomatch EXCLUDE_FROM_ALL)

function(host_fail)
  string(JOIN "" text ${ARGN})
  message(FATAL_ERROR "embedding topomatch: ${text}")
endfunction()

foreach(v IN LISTS host_settings)
  if(NOT "${before_${v}}" STREQUAL "${${v}}" OR NOT "${before_cache_${v}}" STREQUAL "$CACHE{${v}}")
    host_fail("the host's ${v} changed from '${before_${v}}' (cache '${before_cache_${v}}') to '${${v}}' "
      "(cache '$CACHE{${v}}')")
  endif()
endforeach()
foreach(p IN LISTS host_directory_properties)
  get_directory_property(after ${p})
  if(NOT "${before_dir_${p}}" STREQUAL "${after}")
    host_fail("the host directory's ${p} changed from '${before_dir_${p}}' to '${after}'")
  endif()
endforeach()

# Every directory topomatch added and every target and test in them: the libraries only.
function(host_collect_directories dir out_var)
  set(all ${dir})
  get_property(subdirectories DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirectories)
    host_collect_directories(${sub} below)
    list(APPEND all ${below})
  endforeach()
  set(${out_var} ${all} PARENT_SCOPE)
endfunction()
host_collect_directories(${TOPOMATCH_EMBED_SOURCE_DIR} topomatch_directories)
set(allowed_targets topomatch_objects topomatch_static topomatch_sanitize)
if(NOT TOPOMATCH_EMBED_STATIC_ONLY)
  list(APPEND allowed_targets topomatch)
endif()
list(JOIN allowed_targets ", " allowed_text)
foreach(dir IN LISTS topomatch_directories)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS targets)
    if(NOT t IN_LIST allowed_targets)
      host_fail("topomatch made target '${t}' in ${dir}; only ${allowed_text} are expected")
    endif()
  endforeach()
  get_property(tests DIRECTORY ${dir} PROPERTY TESTS)
  if(tests)
    host_fail("topomatch registered tests in ${dir}: ${tests}")
  endif()
endforeach()
# The same by name, for the targets a top-level build makes today.
foreach(t topomatch_tests topomatch_cli topomatch_embed bench_foundation bench_emd bench_index bench_methods
          tune_weights)
  if(TARGET ${t})
    host_fail("target '${t}' exists")
  endif()
endforeach()

# The ALIAS targets name the libraries the package's targets are.
get_target_property(static_target topomatch::topomatch_static ALIASED_TARGET)
get_target_property(static_type ${static_target} TYPE)
get_target_property(main_target topomatch::topomatch ALIASED_TARGET)
get_target_property(main_type ${main_target} TYPE)
if(TOPOMATCH_EMBED_STATIC_ONLY)
  set(expected_main_type STATIC_LIBRARY)
else()
  set(expected_main_type SHARED_LIBRARY)
endif()
if(NOT static_type STREQUAL "STATIC_LIBRARY" OR NOT main_type STREQUAL expected_main_type)
  host_fail("topomatch::topomatch_static is a ${static_type}, topomatch::topomatch a ${main_type} "
    "(expected STATIC_LIBRARY and ${expected_main_type})")
endif()
message(STATUS "embedding topomatch: nothing but ${allowed_text}; the host's settings untouched; "
  "topomatch::topomatch is a ${main_type}")

add_executable(host_c host.c)
target_link_libraries(host_c PRIVATE topomatch::topomatch)
add_executable(host_cpp host.cpp)
target_link_libraries(host_cpp PRIVATE topomatch::topomatch)
add_executable(host_c_static host.c)
target_link_libraries(host_c_static PRIVATE topomatch::topomatch_static)
add_executable(host_cpp_static host.cpp)
target_link_libraries(host_cpp_static PRIVATE topomatch::topomatch_static)
foreach(t host_c host_c_static)
  set_target_properties(${t} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_link_libraries(${t} PRIVATE m)
endforeach()
foreach(t host_c host_cpp host_c_static host_cpp_static)
  target_compile_definitions(${t} PRIVATE TOPOMATCH_EMBED_PROGRAM="${t}")
  target_compile_options(${t} PRIVATE -Wall -Wextra -Wpedantic -Werror)
endforeach()

# A host with its own copy of tinyobjloader: fine beside a topomatch that links the system's one
# (link-only in its interface), duplicate symbols beside one that compiles it in.
get_target_property(static_links topomatch_static INTERFACE_LINK_LIBRARIES)
if(static_links MATCHES "tinyobjloader::tinyobjloader_double")
  find_path(HOST_TINYOBJLOADER_INCLUDE_DIR tiny_obj_loader.h REQUIRED)
  target_include_directories(host_cpp_static SYSTEM PRIVATE ${HOST_TINYOBJLOADER_INCLUDE_DIR})
  target_compile_definitions(host_cpp_static PRIVATE TOPOMATCH_EMBED_OWN_TINYOBJLOADER)
else()
  message(STATUS "embedding topomatch: it compiles tinyobjloader in; host_cpp_static has no copy of its own")
endif()
