# image_source as the real component library over real Fast DDS (a claimed domain:
# tests/support/test_domain.hpp; the probe: tests/support/dds_probe.hpp).
exabot_add_gtest(test_image_source_component SOURCES test_image_source_component.cpp
  LIBS exabot_runtime ${OpenCV_LIBS} TIMEOUT 60)
target_compile_definitions(test_image_source_component PRIVATE
  EXABOT_IMAGE_SOURCE_LIB="$<TARGET_FILE:exabot_image_source_component>")
add_dependencies(test_image_source_component exabot_image_source_component)
# The core (FrameSource and its parameter table), without DDS.
exabot_add_gtest(test_image_source_core SOURCES test_frame_source_core.cpp LIBS exabot_image_source_core TIMEOUT 30)
