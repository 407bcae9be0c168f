# exabot_experiment: the thesis' closed-loop experiments in simulation (README.md).
exabot_add_library(exabot_experiment_core SOURCES src/scenario_core.cpp src/hybrid_core.cpp PUBLIC_LIBS exabot_report)
target_include_directories(exabot_experiment_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

# The scripted teach drivers and the scoring operators (no navigation of their own), loaded by
# name from the compositions exabot_experiment builds, beside the components under test
# (operator_components.cpp: landmark and path experiments; hybrid_operators.cpp: the hybrid ones).
exabot_add_component(exabot_experiment_component
  SOURCES src/operator_components.cpp src/hybrid_operators.cpp
  LIBS exabot_experiment_core exabot_sim_core exabot_maps)

# The program: the command line and the run (exabot_experiment.cpp), the scenario table and
# protocols (app/scenarios.cpp), a phase (app/phase.cpp), the result JSON (app/report.cpp), the
# HTML run report (app/run_report.cpp, --report: tools/report's exabot_report).
exabot_add_executable(exabot_experiment
  SOURCES exabot_experiment.cpp app/scenarios.cpp app/hybrid_scenarios.cpp app/phase.cpp app/report.cpp app/run_report.cpp
  LIBS exabot_experiment_core exabot_cli exabot_runtime exabot_sim_core exabot_maps exabot_teach_replay exabot_report
       opencv_imgproc yaml-cpp)
target_compile_definitions(exabot_experiment PRIVATE EXABOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The executor loads these by name at run time.
add_dependencies(exabot_experiment exabot_experiment_component exabot_simulator_component exabot_robot_io_component
  exabot_landmark_mapper_component exabot_landmark_navigator_component exabot_path_follower_component
  exabot_cmd_mux_component)
# The hybrid scenarios' mission (components/mission), once it is in the tree.
if(TARGET exabot_mission_component)
  add_dependencies(exabot_experiment exabot_mission_component)
endif()
