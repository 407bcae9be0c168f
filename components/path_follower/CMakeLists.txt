# Path follower room (thesis Ch. 4). The middleware-free core lives in core/; the DDS
# component shell in shell/ (subscribe /camera/image_raw, publish /cmd_vel, detection, debug image).
add_subdirectory(core)
# The DDS shell: subscribes image_raw, publishes cmd_vel, ~/detection, ~/debug_image.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/shell/CMakeLists.txt)
  add_subdirectory(shell)
endif()
