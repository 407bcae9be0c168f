# exabot_experiment: the thesis' closed-loop experiments in simulation (README.md).
exabot_add_library(exabot_experiment_core SOURCES src/scenario_core.cpp)
target_include_directories(exabot_experiment_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)

# The scripted operators (teach/replay over the teach_replay core, path following over the
# path_follower core), loaded by name from the compositions exabot_experiment builds.
exabot_add_component(exabot_experiment_component
  SOURCES src/operator_components.cpp
  LIBS exabot_experiment_core exabot_teach_replay exabot_features exabot_path_follower_core exabot_sim_core exabot_maps)

exabot_add_executable(exabot_experiment SOURCES exabot_experiment.cpp
  LIBS exabot_experiment_core exabot_runtime exabot_sim_core yaml-cpp)
target_compile_definitions(exabot_experiment PRIVATE EXABOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The executor loads these by name at run time.
add_dependencies(exabot_experiment exabot_experiment_component exabot_simulator_component exabot_robot_io_component)
