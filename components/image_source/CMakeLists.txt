exabot_add_library(exabot_image_source_core SOURCES src/frame_source.cpp
  PUBLIC_LIBS ${OpenCV_LIBS})
exabot_add_component(exabot_image_source_component
  SOURCES src/image_source_component.cpp
  LIBS exabot_image_source_core exabot_image_conversion)
