# The command-line layer (tools/cli) and the tools ported to it: exit statuses and flag names.
exabot_add_gtest(test_cli SOURCES test_cli.cpp LIBS exabot_cli TIMEOUT 30)

# The tools themselves, run as programs. They are defined in folders added after this one, so the
# test is made at the end of the top folder, over the tools this build has (EXABOT_ONLY may leave
# some out).
function(exabot_cli_add_tool_test)
  set(_tools "")
  foreach(t IN ITEMS exabot_topic exabot_bag exabot_bag_test_pub exabot_bench_bag exabot_sim_render
                     exabot_bench_sim_render exabot_sim_crop_texture exabot_bench_transport exabot_sim_robot
                     exabot_path_eval exabot_bench_path exabot_experiment exabot_replay_eval
                     exabot_bench_replay exabot_feature_eval exabot_train_grief exabot_bench_features
                     exabot_map exabot_bench_graph exabot_mission exabot_node exabot_param
                     exabot_service exabot_bench_bridge)
    if(TARGET ${t})
      list(APPEND _tools ${t})
    endif()
  endforeach()
  if(NOT _tools)
    return()
  endif()
  exabot_add_gtest(test_cli_tool_exit_status SOURCES ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/test_tool_exit_status.cpp LIBS exabot_testkit_core TIMEOUT 120)
  string(REPLACE ";" "," _tools_text "${_tools}")
  target_compile_definitions(test_cli_tool_exit_status PRIVATE
    EXABOT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" EXABOT_CLI_TOOLS="${_tools_text}")
  add_dependencies(test_cli_tool_exit_status ${_tools})
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL exabot_cli_add_tool_test)
