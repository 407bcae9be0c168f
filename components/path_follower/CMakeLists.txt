# Path follower room (thesis Ch. 4). The middleware-free core lives in core/; the DDS
# component shell (subscribe /camera/image_raw, publish /cmd_vel, detection, debug image)
# is added next to it later.
add_subdirectory(core)
