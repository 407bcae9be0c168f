exabot_add_gtest(test_features
  SOURCES
    test_star.cpp
    test_brief.cpp
    test_matching_heading.cpp
    test_factory.cpp
    test_hamming.cpp
    test_frame_pipeline.cpp
  LIBS exabot_features opencv_imgproc
  TIMEOUT 120)
# White-box access to the STAR detector's integral-image sums.
target_include_directories(test_features PRIVATE ${PROJECT_SOURCE_DIR}/components/features/src)
