# Component tests: robot_io and sim_exabot loaded as real component libraries, talking to a
# test Probe component over Fast DDS, to the simulator over UDP loopback and pseudo-terminals.
# Each test program claims its DDS domain (exabot/testkit/test_domain.hpp).
add_library(exabot_robot_io_probe_component SHARED probe_component.cpp)
target_link_libraries(exabot_robot_io_probe_component PUBLIC exabot_runtime)
target_include_directories(exabot_robot_io_probe_component PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(exabot_robot_io_probe_component PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/lib)
exabot_target_defaults(exabot_robot_io_probe_component)

set(_defs
  EXABOT_PROBE_LIB="$<TARGET_FILE:exabot_robot_io_probe_component>"
  EXABOT_ROBOT_IO_LIB="$<TARGET_FILE:exabot_robot_io_component>"
  EXABOT_SIM_EXABOT_LIB="$<TARGET_FILE:exabot_sim_exabot_component>"
  EXABOT_EXECUTOR="$<TARGET_FILE:exabot_executor>"
  EXABOT_SIM_ROBOT="$<TARGET_FILE:exabot_sim_robot>")
foreach(t udp serial)
  exabot_add_gtest(test_robot_io_component_${t} SOURCES test_component_${t}.cpp
                   LIBS exabot_testkit_core exabot_runtime exabot_robot_io_probe_component exabot_robot_sim TIMEOUT 90)
  target_compile_definitions(test_robot_io_component_${t} PRIVATE ${_defs})
  target_include_directories(test_robot_io_component_${t} PRIVATE ${PROJECT_SOURCE_DIR}/tests/executor)
  add_dependencies(test_robot_io_component_${t} exabot_executor exabot_sim_robot exabot_robot_io_component
                   exabot_sim_exabot_component)
endforeach()
