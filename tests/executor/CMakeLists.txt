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

# The seasonal keyframe configuration documented in components/landmark_mapper/README.md and
# components/landmark_navigator/README.md, as --set overrides of the shipped compositions.
add_test(NAME params_check_teach_keyframe
         COMMAND exabot_executor params/teach.yaml --set landmark_mapper.track_landmarks=false
                 --set landmark_mapper.keyframe_spacing_m=0.2 --set landmark_mapper.extractor=grief_vote
                 --set landmark_mapper.max_features=3000 --set landmark_mapper.clahe_clip=4 --check
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME params_check_replay_keyframe
         COMMAND exabot_executor params/replay.yaml --set landmark_navigator.extractor=grief_vote
                 --set landmark_navigator.max_features=3000 --set landmark_navigator.clahe_clip=4
                 --set landmark_navigator.ratio=1.0 --set landmark_navigator.vote_weight=ratio
                 --set landmark_navigator.weight_exponent=0.5 --set landmark_navigator.vertical_bin_width_px=20
                 --set landmark_navigator.peak_by_window=true --set landmark_navigator.visibility_margin_m=0.1 --check
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(params_check_teach_keyframe params_check_replay_keyframe PROPERTIES ENVIRONMENT "ROS_DOMAIN_ID=99" TIMEOUT 60)

# A second DDS vendor (Cyclone DDS) as stand-in for ROS 2 tools, and two hosts in network
# namespaces (netns uses the probe component of interop).
add_subdirectory(interop)
add_subdirectory(netns)
