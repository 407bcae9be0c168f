# Middleware-free core of landmark teach and replay (thesis Ch. 5), shared by the
# landmark_mapper and landmark_navigator component shells.
exabot_add_library(exabot_teach_replay
  SOURCES src/config.cpp src/histogram.cpp src/replayer.cpp src/teacher.cpp
          src/navigator.cpp src/teleop.cpp src/odometry_history.cpp
  PUBLIC_LIBS exabot_maps exabot_features exabot_config opencv_core)

# The Fig. 5.2 overlay, kept out of the core (drawing is not navigation).
exabot_add_library(exabot_teach_replay_debug
  SOURCES src/debug_view.cpp
  PUBLIC_LIBS exabot_teach_replay opencv_core PRIVATE_LIBS opencv_imgproc)
