# exabot_path_follower_cuda: optional CUDA Quick shift (see quick_shift_cuda.hpp).
# Built only when EXABOT_WITH_CUDA is ON and a working CUDA compiler is found. Anything else
# (option off, no nvcc, a compiler or CMake that cannot build for our architectures) leaves
# the target out, prints one STATUS line saying why, and the configure goes on.
#
# Where nvcc is looked for: CMAKE_CUDA_COMPILER if given (an empty value means "no CUDA"),
# else the CUDACXX environment variable, else nvcc on PATH, else /usr/local/cuda/bin/nvcc.
# Architectures: EXABOT_CUDA_ARCHITECTURES (default 80;90 = Ampere A100 and Hopper H100/H200,
# each as SASS plus PTX, so newer GPUs JIT from the PTX). CUDA 13 builds sm_75 and newer only;
# "native" is not used so that CI machines without a GPU build the same binary.
set(EXABOT_CUDA_ARCHITECTURES "80;90" CACHE STRING
    "CUDA architectures of exabot_path_follower_cuda (CMAKE_CUDA_ARCHITECTURES syntax)")

set(_exabot_cuda_why "")
if(NOT EXABOT_WITH_CUDA)
  set(_exabot_cuda_why "EXABOT_WITH_CUDA is OFF")
else()
  if(NOT DEFINED CMAKE_CUDA_COMPILER AND NOT DEFINED ENV{CUDACXX})
    # Only PATH, as CMake's own compiler search (not the system prefixes such as /usr/local/bin).
    find_program(_exabot_nvcc_on_path nvcc NO_CACHE NO_DEFAULT_PATH PATHS ENV PATH)
    if(NOT _exabot_nvcc_on_path AND EXISTS /usr/local/cuda/bin/nvcc)
      # check_language tests the compiler in a child CMake, which inherits this environment.
      set(ENV{CUDACXX} /usr/local/cuda/bin/nvcc)
    endif()
  endif()
  include(CheckLanguage)
  check_language(CUDA)
  if(NOT CMAKE_CUDA_COMPILER)
    set(_exabot_cuda_why "no working CUDA compiler (set CMAKE_CUDA_COMPILER or CUDACXX, or put nvcc on PATH)")
  else()
    # check_language only tried the toolkit's default architecture. Build a probe project with
    # ours before enable_language(), which would stop the whole configure on failure (a CMake
    # too old for the toolkit, an architecture the toolkit dropped). Cached per compiler, archs
    # and CMake version; after repairing a toolkit in place, reconfigure with
    # -UEXABOT_CUDA_PROBE_KEY to probe again.
    set(_exabot_probe_key "${CMAKE_CUDA_COMPILER}|${EXABOT_CUDA_ARCHITECTURES}|${CMAKE_VERSION}")
    if(NOT EXABOT_CUDA_PROBE_KEY STREQUAL _exabot_probe_key)
      set(_probe_dir ${CMAKE_CURRENT_BINARY_DIR}/cuda_probe)
      file(REMOVE_RECURSE ${_probe_dir})
      string(REPLACE ";" " " _archs "${EXABOT_CUDA_ARCHITECTURES}")
      file(WRITE ${_probe_dir}/src/CMakeLists.txt
        "cmake_minimum_required(VERSION ${CMAKE_VERSION})\n"
        "set(CMAKE_CUDA_ARCHITECTURES ${_archs})\n"
        "project(exabot_cuda_probe LANGUAGES CUDA)\n")
      execute_process(
        COMMAND ${CMAKE_COMMAND} -S ${_probe_dir}/src -B ${_probe_dir}/build -G ${CMAKE_GENERATOR}
                "-DCMAKE_CUDA_COMPILER=${CMAKE_CUDA_COMPILER}"
                "-DCMAKE_CUDA_HOST_COMPILER=${CMAKE_CUDA_HOST_COMPILER}"
        RESULT_VARIABLE _probe_rc OUTPUT_VARIABLE _probe_out ERROR_VARIABLE _probe_out)
      if(_probe_rc EQUAL 0)
        set(_probe_ok TRUE)
      else()
        set(_probe_ok FALSE)
        file(WRITE ${_probe_dir}/probe.log "${_probe_out}")
      endif()
      set(EXABOT_CUDA_PROBE_OK ${_probe_ok} CACHE INTERNAL "CUDA probe result")
      set(EXABOT_CUDA_PROBE_KEY "${_exabot_probe_key}" CACHE INTERNAL "CUDA probe inputs")
    endif()
    if(NOT EXABOT_CUDA_PROBE_OK)
      set(_exabot_cuda_why "${CMAKE_CUDA_COMPILER} cannot build for architectures ${EXABOT_CUDA_ARCHITECTURES} with CMake ${CMAKE_VERSION} (log: ${CMAKE_CURRENT_BINARY_DIR}/cuda_probe/probe.log)")
    endif()
  endif()
endif()

if(_exabot_cuda_why)
  message(STATUS "path_follower: CUDA Quick shift not built: ${_exabot_cuda_why}")
  return()
endif()

if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
  set(CMAKE_CUDA_ARCHITECTURES ${EXABOT_CUDA_ARCHITECTURES})
endif()
enable_language(CUDA)
message(STATUS "path_follower: CUDA Quick shift built with ${CMAKE_CUDA_COMPILER} "
               "${CMAKE_CUDA_COMPILER_VERSION}, architectures ${EXABOT_CUDA_ARCHITECTURES}")

# A shared library so that its users link it as a plain C++ library: the CUDA runtime is
# linked into it (static cudart), and no other folder has to enable the CUDA language.
add_library(exabot_path_follower_cuda SHARED src/quick_shift_cuda.cpp src/quick_shift_cuda.cu)
set_target_properties(exabot_path_follower_cuda PROPERTIES
  POSITION_INDEPENDENT_CODE ON
  CUDA_ARCHITECTURES "${EXABOT_CUDA_ARCHITECTURES}"
  CUDA_STANDARD 17
  CUDA_STANDARD_REQUIRED ON
  CUDA_RUNTIME_LIBRARY Static)
target_include_directories(exabot_path_follower_cuda PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(exabot_path_follower_cuda PUBLIC exabot_path_follower_core ${OpenCV_LIBS})
string(REPLACE ";" "," _exabot_archs_text "${EXABOT_CUDA_ARCHITECTURES}")
target_compile_definitions(exabot_path_follower_cuda INTERFACE EXABOT_HAVE_PATH_FOLLOWER_CUDA=1
                           PRIVATE EXABOT_CUDA_ARCHS="${_exabot_archs_text}")
# The project's warnings (ExabotHelpers) for the C++ file; nvcc gets its host-side subset.
# exabot_target_defaults is not used: it would pass -Wpedantic etc. to nvcc as well.
target_compile_features(exabot_path_follower_cuda PUBLIC cxx_std_20)
target_compile_options(exabot_path_follower_cuda PRIVATE
  "$<$<COMPILE_LANGUAGE:CXX>:-Wall;-Wextra;-Wpedantic;-Wshadow>"
  $<$<COMPILE_LANGUAGE:CUDA>:-Xcompiler=-Wall,-Wextra>)

# CPU vs GPU time and agreement on real frames (exits 2 without a device).
exabot_add_benchmark(exabot_bench_quick_shift_cuda SOURCES bench/bench_quick_shift_cuda.cpp
  LIBS exabot_path_follower_cuda exabot_path_follower_core exabot_atomic_file ${OpenCV_LIBS})
