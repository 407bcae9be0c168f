# exabot_features: detectors, descriptors, matching and heading estimation (thesis Ch. 6).
exabot_add_library(exabot_features STATIC
  SOURCES
    src/star.cpp
    src/brief.cpp
    src/usurf.cpp
    src/factory.cpp
    src/pair_sets.cpp
    src/hamming.cpp
    src/matching.cpp
    src/frame_pipeline.cpp
    src/heading.cpp
  PUBLIC_LIBS ${OpenCV_LIBS} exabot_config
  PRIVATE_LIBS exabot_atomic_file
)
# The pair sets are data files compiled in (src/pair_sets.cpp #includes them).
target_include_directories(exabot_features PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/data ${CMAKE_CURRENT_SOURCE_DIR}/src)
set_property(SOURCE src/pair_sets.cpp APPEND PROPERTY OBJECT_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/data/brief_pairs.inc ${CMAKE_CURRENT_SOURCE_DIR}/data/grief_pairs.inc
  ${CMAKE_CURRENT_SOURCE_DIR}/data/grief_vote_pairs.inc)
