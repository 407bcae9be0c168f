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

foreach(t composition composition_files runtime executor_cli ros_graph)
  exabot_add_gtest(test_executor_${t} SOURCES test_${t}.cpp LIBS exabot_testkit_core exabot_runtime exabot_test_components_component
                   TIMEOUT 120)
  target_compile_definitions(test_executor_${t} PRIVATE ${_exec_test_defs})
  add_dependencies(test_executor_${t} exabot_executor)
endforeach()

# Services and clients on the rmw_fastrtps request/reply mapping (raw Fast DDS peers in the test).
exabot_add_gtest(test_executor_services SOURCES test_services.cpp LIBS exabot_testkit exabot_runtime TIMEOUT 60)

# Runtime parameters: the ParameterStore of executor/src and the six parameter services of a node.
exabot_add_gtest(test_parameter_server SOURCES test_parameter_server.cpp LIBS exabot_testkit exabot_runtime TIMEOUT 60)
target_include_directories(test_parameter_server PRIVATE ${PROJECT_SOURCE_DIR}/executor/src)

exabot_add_gtest(test_atomic_file SOURCES test_atomic_file.cpp LIBS exabot_atomic_file TIMEOUT 30)
exabot_add_gtest(test_frame_type_support SOURCES test_frame_type_support.cpp LIBS exabot_runtime TIMEOUT 30)

# exabot_with_test_domain (executor/testkit) runs the commands below in a claimed DDS domain.

# Every composition in params/ must validate (components are constructed, nothing is started;
# input files and folders and output folders must exist), run from a folder that is not the
# source tree: relative paths in a composition resolve against its own folder. CI has no robot
# hardware: devices are not checked (--no-device-check). The replay compositions read a taught
# map: they get an empty folder of the working directory (a relative --set resolves there).
set(_check_dir ${CMAKE_CURRENT_BINARY_DIR}/params_check)
add_test(NAME params_check_setup COMMAND ${CMAKE_COMMAND} -E make_directory ${_check_dir}/taught_map)
set_tests_properties(params_check_setup PROPERTIES FIXTURES_SETUP params_check_dir)
set(_check_args_replay --set landmark_navigator.map_path=taught_map)
file(GLOB _compositions CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/params/*.yaml)
foreach(f IN LISTS _compositions)
  get_filename_component(n ${f} NAME_WE)
  add_test(NAME params_check_${n} COMMAND exabot_with_test_domain $<TARGET_FILE:exabot_executor> ${f}
                                          ${_check_args_${n}} --check --no-device-check
           WORKING_DIRECTORY ${_check_dir})
  set_tests_properties(params_check_${n} PROPERTIES TIMEOUT 60 FIXTURES_REQUIRED params_check_dir)
endforeach()

# The seasonal keyframe configuration documented in components/landmark_mapper/README.md and
# components/landmark_navigator/README.md, as --set overrides of the shipped compositions.
add_test(NAME params_check_teach_keyframe
         COMMAND exabot_with_test_domain $<TARGET_FILE:exabot_executor> ${PROJECT_SOURCE_DIR}/params/teach.yaml
                 --set landmark_mapper.track_landmarks=false
                 --set landmark_mapper.keyframe_spacing_m=0.2 --set landmark_mapper.extractor=grief_vote
                 --set landmark_mapper.max_features=3000 --set landmark_mapper.clahe_clip=4 --check --no-device-check
         WORKING_DIRECTORY ${_check_dir})
add_test(NAME params_check_replay_keyframe
         COMMAND exabot_with_test_domain $<TARGET_FILE:exabot_executor> ${PROJECT_SOURCE_DIR}/params/replay.yaml
                 ${_check_args_replay}
                 --set landmark_navigator.extractor=grief_vote
                 --set landmark_navigator.max_features=3000 --set landmark_navigator.clahe_clip=4
                 --set landmark_navigator.ratio=1.0 --set landmark_navigator.vote_weight=ratio
                 --set landmark_navigator.weight_exponent=0.5 --set landmark_navigator.vertical_bin_width_px=20
                 --set landmark_navigator.peak_by_window=true --set landmark_navigator.visibility_margin_m=0.1
                 --check --no-device-check
         WORKING_DIRECTORY ${_check_dir})
set_tests_properties(params_check_teach_keyframe params_check_replay_keyframe PROPERTIES
                     TIMEOUT 60 FIXTURES_REQUIRED params_check_dir)

# The parameter blocks of the component READMEs equal `exabot_executor --describe-class CLASS
# --markdown` (tools/update_readme_params.sh rewrites them).
exabot_add_gtest(readme_parameter_tables SOURCES test_readme_parameter_tables.cpp LIBS exabot_testkit_core TIMEOUT 120)
target_compile_definitions(readme_parameter_tables PRIVATE ${_exec_test_defs})
add_dependencies(readme_parameter_tables exabot_executor)
# The component libraries are defined after this folder: depend on those built, once all are known.
function(exabot_readme_parameter_tables_depends)
  foreach(c exabot_cmd_mux_component exabot_teleop_component exabot_image_source_component
            exabot_path_follower_component exabot_landmark_mapper_component exabot_landmark_navigator_component
            exabot_simulator_component exabot_robot_io_component exabot_sim_exabot_component
            exabot_mission_component)
    if(TARGET ${c})
      add_dependencies(readme_parameter_tables ${c})
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL exabot_readme_parameter_tables_depends)

# A second DDS vendor (Cyclone DDS) as stand-in for ROS 2 tools, and two hosts in network
# namespaces (netns uses the probe component of interop).
add_subdirectory(interop)
add_subdirectory(netns)

# The parameter tables of the cores (exabot_config; no DDS).
exabot_add_gtest(test_param_table SOURCES config/test_param_table.cpp LIBS exabot_config TIMEOUT 30)
