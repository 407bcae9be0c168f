# Interoperability with a second DDS vendor (Cyclone DDS, as rmw_cyclonedds uses): a Cyclone C
# program (gtest) exchanges ROS 2 typed messages with exabot_executor. The IDL is compiled by
# Cyclone's idlc at build time into this build folder.
find_package(CycloneDDS QUIET)
find_program(CYCLONE_IDLC idlc)

# The probe component (also used by tests/executor/netns).
exabot_add_component(exabot_interop_probe_component SOURCES probe_component.cpp)

if(NOT CycloneDDS_FOUND OR NOT CYCLONE_IDLC)
  message(STATUS "tests/executor/interop: Cyclone DDS (cyclonedds-dev, idlc) not found; Cyclone test not built")
  return()
endif()

set(_gen ${CMAKE_CURRENT_BINARY_DIR}/cyclone_gen)
add_custom_command(
  OUTPUT ${_gen}/ros2_types.c ${_gen}/ros2_types.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}
  COMMAND ${CYCLONE_IDLC} -x final -o ${_gen} ${CMAKE_CURRENT_SOURCE_DIR}/ros2_types.idl
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ros2_types.idl
  COMMENT "idlc: tests/executor/interop/ros2_types.idl"
  VERBATIM)
add_library(exabot_interop_cyclone_types STATIC ${_gen}/ros2_types.c)
target_include_directories(exabot_interop_cyclone_types PUBLIC ${_gen})
target_link_libraries(exabot_interop_cyclone_types PUBLIC CycloneDDS::ddsc)
set_target_properties(exabot_interop_cyclone_types PROPERTIES POSITION_INDEPENDENT_CODE ON)

exabot_add_gtest(exabot_cyclone_interop_test
  SOURCES cyclone_interop_test.cpp
  LIBS exabot_testkit_core exabot_interop_cyclone_types ${OpenCV_LIBS}
  TIMEOUT 60)
target_include_directories(exabot_cyclone_interop_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The test starts these as child processes.
add_dependencies(exabot_cyclone_interop_test exabot_executor exabot_interop_probe_component
                 exabot_image_source_component)
