# One place for build hygiene: C++20 and the project's warnings on every target.
include_guard(GLOBAL)

# exabot_target_defaults(<target>): C++20 and -Wall -Wextra -Wpedantic -Wshadow.
function(exabot_target_defaults tgt)
  target_compile_features(${tgt} PUBLIC cxx_std_20)
  get_target_property(_type ${tgt} TYPE)
  if(NOT _type STREQUAL "INTERFACE_LIBRARY")
    target_compile_options(${tgt} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  endif()
endfunction()

# exabot_add_library(<name> [STATIC|SHARED] SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...]
#                    [INCLUDE_DIRS ...])
# INCLUDE_DIRS are PUBLIC include directories (default: the calling folder's include/).
function(exabot_add_library name)
  cmake_parse_arguments(A "STATIC;SHARED" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS;INCLUDE_DIRS" ${ARGN})
  set(_kind STATIC)
  if(A_SHARED)
    set(_kind SHARED)
  endif()
  add_library(${name} ${_kind} ${A_SOURCES})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(NOT A_INCLUDE_DIRS)
    set(A_INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include)
  endif()
  target_include_directories(${name} PUBLIC ${A_INCLUDE_DIRS})
  target_link_libraries(${name} PUBLIC ${A_PUBLIC_LIBS} PRIVATE ${A_PRIVATE_LIBS})
  exabot_target_defaults(${name})
endfunction()

# exabot_add_executable(<name> SOURCES ... [LIBS ...]): a program in build/bin/.
function(exabot_add_executable name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS})
  exabot_target_defaults(${name})
endfunction()

# exabot_add_gtest(<name> SOURCES ... [LIBS ...] [LABELS ...] [TIMEOUT s]):
# a GoogleTest program registered with ctest (one ctest entry per program).
# Tests find ../shared through the EXABOT_SHARED_DIR compile definition and the
# build tree through EXABOT_BUILD_DIR.
function(exabot_add_gtest name)
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    EXABOT_SHARED_DIR="${EXABOT_SHARED_DIR}"
    EXABOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    EXABOT_BUILD_DIR="${PROJECT_BINARY_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  exabot_target_defaults(${name})
  add_test(NAME ${name} COMMAND ${name} --gtest_color=no)
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${A_TIMEOUT}
    ENVIRONMENT "EXABOT_SHARED_DIR=${EXABOT_SHARED_DIR};EXABOT_BUILD_DIR=${PROJECT_BINARY_DIR}")
  if(A_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${A_LABELS}")
  endif()
endfunction()

# exabot_add_component_test(<name> SOURCES ... [LIBS ...] [COMPONENTS ...] [TIMEOUT s] [LABELS ...]):
# a GoogleTest program with the component test kit (exabot_testkit, executor/testkit: a claimed
# DDS domain, the DDS probe, the in-process harness). COMPONENTS are the component library
# targets the test loads by name (exabot_add_component): built before the test, and their folder
# is on the test's EXABOT_COMPONENT_PATH. TIMEOUT defaults to 60 s.
function(exabot_add_component_test name)
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;LIBS;COMPONENTS;LABELS" ${ARGN})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 60)
  endif()
  exabot_add_gtest(${name} SOURCES ${A_SOURCES} LIBS exabot_testkit ${A_LIBS} TIMEOUT ${A_TIMEOUT} LABELS ${A_LABELS})
  set(_dirs "")
  foreach(c IN LISTS A_COMPONENTS)
    add_dependencies(${name} ${c})
    list(APPEND _dirs "$<TARGET_FILE_DIR:${c}>")
  endforeach()
  if(_dirs)
    list(JOIN _dirs ":" _path)
    set_property(TEST ${name} APPEND PROPERTY ENVIRONMENT "EXABOT_COMPONENT_PATH=${_path}")
  endif()
endfunction()

# exabot_add_benchmark(<name> SOURCES ... [LIBS ...]): a benchmark program in build/bin/
# (Google Benchmark available as benchmark::benchmark; or a plain program with --json).
function(exabot_add_benchmark name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE ${A_LIBS})
  target_compile_definitions(${name} PRIVATE EXABOT_SHARED_DIR="${EXABOT_SHARED_DIR}")
  exabot_target_defaults(${name})
endfunction()

# exabot_add_component(<library> SOURCES ... [LIBS ...]): a component shared library
# lib<library>.so in build/lib that exabot_executor loads by name. Name it exabot_<x>_component
# so that `exabot_executor --list` finds it.
function(exabot_add_component name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  add_library(${name} SHARED ${A_SOURCES})
  target_link_libraries(${name} PRIVATE exabot_runtime ${A_LIBS})
  exabot_target_defaults(${name})
endfunction()
