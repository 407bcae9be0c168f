# exabot_path_follower_core: segmentation-based path detection and control (thesis Ch. 4).
set(_sources
  src/config.cpp
  src/horizon.cpp
  src/preprocess.cpp
  src/graph_segmentation.cpp
  src/quick_shift.cpp
  src/segment_stats.cpp
  src/path_model.cpp
  src/contour.cpp
  src/control.cpp
  src/path_detector.cpp
  src/debug_draw.cpp)
exabot_add_library(exabot_path_follower_core
  SOURCES ${_sources}
  PUBLIC_LIBS ${OpenCV_LIBS} exabot_config
  PRIVATE_LIBS Eigen3::Eigen)

# ---- Optional CUDA Quick shift (cuda/): target exabot_path_follower_cuda only when
# EXABOT_WITH_CUDA is ON and a working CUDA compiler is found; otherwise one STATUS line says why.
add_subdirectory(cuda)
# ---- end of the optional CUDA block
