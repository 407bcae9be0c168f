cmake_minimum_required(VERSION 3.25)
project(exabot_nav VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

set(EXABOT_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "Folder holding the shared data sets (data/stromovka, data/season_pair, ...)")
get_filename_component(EXABOT_SHARED_DIR "${EXABOT_SHARED_DIR}" ABSOLUTE)
# Semicolon list of folders to build (default: all). Lets one part be built alone.
set(EXABOT_ONLY "" CACHE STRING "Build only these folders (semicolon list), e.g. components/features")
option(EXABOT_WITH_CUDA "Build optional CUDA kernels when a CUDA compiler is found" ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(ExabotHelpers)

find_package(Threads REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d videoio ximgproc)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)

enable_testing()

# Folders in dependency order. Each holds a CMakeLists.txt; its tests live under tests/<folder>.
# Where the web and Node.js tests find their npm packages and scripts (fixture web_node, tests/web).
set(EXABOT_NODE_WEB_DIR ${PROJECT_BINARY_DIR}/node_web)

set(EXABOT_FOLDERS
  idl
  executor
  executor/testkit  # the component test kit (exabot_testkit): after the runtime, before every test
  components/image_conversion
  components/features
  components/path_follower
  maps
  components/teach_replay
  components/landmark_shell
  components/landmark_mapper
  components/landmark_navigator
  robot_io
  components/image_source
  components/cmd_mux
  components/teleop
  components/simulator
  components/mission
  components/foxglove_bridge  # the Foxglove WebSocket bridge and operator page (links tools/node, tools/param, tools/bag)
  params  # the shipped compositions: no CMakeLists.txt; tests/params runs them as the README says
)
foreach(folder IN LISTS EXABOT_FOLDERS)
  if(EXABOT_ONLY AND NOT folder IN_LIST EXABOT_ONLY)
    continue()
  endif()
  if(EXISTS ${PROJECT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  endif()
  if(EXISTS ${PROJECT_SOURCE_DIR}/tests/${folder}/CMakeLists.txt)
    add_subdirectory(tests/${folder} ${PROJECT_BINARY_DIR}/tests_build/${folder})
  endif()
endforeach()

# Browser/Node.js test plumbing (npm fixture web_node, the headless Chromium driver tests/web/cdp.mjs).
add_subdirectory(tests/web ${PROJECT_BINARY_DIR}/tests_build/web)

# Every tools/<name>/ with a CMakeLists.txt is a program (or a few); selectable as tools/<name>.
file(GLOB _tool_lists RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tools/*/CMakeLists.txt)
list(SORT _tool_lists)
foreach(tool_list IN LISTS _tool_lists)
  get_filename_component(folder ${tool_list} DIRECTORY)
  if(EXABOT_ONLY AND NOT folder IN_LIST EXABOT_ONLY)
    continue()
  endif()
  add_subdirectory(${folder})
  if(EXISTS ${PROJECT_SOURCE_DIR}/tests/${folder}/CMakeLists.txt)
    add_subdirectory(tests/${folder} ${PROJECT_BINARY_DIR}/tests_build/${folder})
  endif()
endforeach()
