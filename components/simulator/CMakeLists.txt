# Simulator: a middleware-free core (world, camera, renderer); the DDS shell that publishes
# /camera/image_raw, /clock and /sim/ground_truth in shell/.
add_subdirectory(core)
# The DDS shell (simulator component: camera, /clock, ground truth, embedded ExaBot firmware).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/shell/CMakeLists.txt)
  add_subdirectory(shell)
endif()
