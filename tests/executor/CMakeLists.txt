# Components used only by the tests: built as a real component library.
add_library(exabot_test_components_component SHARED test_components.cpp)
target_link_libraries(exabot_test_components_component PUBLIC exabot_runtime)
target_include_directories(exabot_test_components_component PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(exabot_test_components_component PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/lib)
exabot_target_defaults(exabot_test_components_component)

set(_exec_test_defs
  EXABOT_TEST_COMPONENTS_LIB="$<TARGET_FILE:exabot_test_components_component>"
  EXABOT_TEST_LIB_DIR="${PROJECT_BINARY_DIR}/tests/lib"
  EXABOT_EXECUTOR="$<TARGET_FILE:exabot_executor>")

foreach(t composition runtime executor_cli ros_graph)
  exabot_add_gtest(test_executor_${t} SOURCES test_${t}.cpp LIBS exabot_runtime exabot_test_components_component
                   TIMEOUT 120)
  target_compile_definitions(test_executor_${t} PRIVATE ${_exec_test_defs})
  add_dependencies(test_executor_${t} exabot_executor)
endforeach()

exabot_add_gtest(test_atomic_file SOURCES test_atomic_file.cpp LIBS exabot_atomic_file TIMEOUT 30)
exabot_add_gtest(test_frame_type_support SOURCES test_frame_type_support.cpp LIBS exabot_runtime TIMEOUT 30)

# Every composition in params/ must validate (components are constructed, nothing is started).
file(GLOB _compositions CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/params/*.yaml)
foreach(f IN LISTS _compositions)
  get_filename_component(n ${f} NAME_WE)
  add_test(NAME params_check_${n} COMMAND exabot_executor ${f} --check WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(params_check_${n} PROPERTIES ENVIRONMENT "ROS_DOMAIN_ID=99" TIMEOUT 60)
endforeach()

# A second DDS vendor (Cyclone DDS) as stand-in for ROS 2 tools, and two hosts in network
# namespaces (netns uses the probe component of interop).
add_subdirectory(interop)
add_subdirectory(netns)
