exabot_add_gtest(test_features
  SOURCES
    test_star.cpp
    test_brief.cpp
    test_matching_heading.cpp
    test_factory.cpp
  LIBS exabot_features
  TIMEOUT 120)
# White-box access to the STAR detector's integral-image sums.
target_include_directories(test_features PRIVATE ${PROJECT_SOURCE_DIR}/components/features/src)
