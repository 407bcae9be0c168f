# The component runtime (library exabot_runtime), the exabot_executor program, and
# exabot_atomic_file (crash-safe whole-file writes for every tool and the map store; no DDS).
find_package(fastrtps REQUIRED)
add_subdirectory(config)

exabot_add_library(exabot_atomic_file SOURCES src/atomic_file.cpp)

add_library(exabot_runtime SHARED
  src/context.cpp
  src/dispatcher.cpp
  src/runtime.cpp
  src/service.cpp
  src/parameter_server.cpp
  src/composition.cpp
  src/executor.cpp)
target_include_directories(exabot_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(exabot_runtime PUBLIC exabot_config exabot_atomic_file exabot_msgs fastrtps yaml-cpp Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(exabot_runtime PRIVATE EXABOT_BUILD_LIB_DIR="${CMAKE_LIBRARY_OUTPUT_DIRECTORY}")
exabot_target_defaults(exabot_runtime)

exabot_add_executable(exabot_executor SOURCES src/main.cpp LIBS exabot_runtime)
