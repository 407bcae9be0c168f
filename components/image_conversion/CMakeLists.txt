# sensor_msgs/Image <-> cv::Mat for component shells (middleware types, no DDS entities).
exabot_add_library(exabot_image_conversion SOURCES src/image_conversion.cpp
  PUBLIC_LIBS exabot_msgs ${OpenCV_LIBS})
