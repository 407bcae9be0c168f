# image_source: the middleware-free frame source (folder, video file, camera) in core/, the DDS
# shell that publishes image_raw in shell/.
exabot_add_library(exabot_image_source_core SOURCES core/src/frame_source.cpp
  PUBLIC_LIBS ${OpenCV_LIBS} exabot_config INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/core/include)
exabot_add_component(exabot_image_source_component
  SOURCES shell/image_source_component.cpp
  LIBS exabot_image_source_core exabot_image_conversion)
