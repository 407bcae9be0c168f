# image_source as the real component library over real Fast DDS (a claimed domain:
# exabot/testkit/test_domain.hpp; the probe: exabot/testkit/dds_probe.hpp).
exabot_add_gtest(test_image_source_component SOURCES test_image_source_component.cpp
  LIBS exabot_testkit exabot_runtime ${OpenCV_LIBS} TIMEOUT 60)
target_compile_definitions(test_image_source_component PRIVATE
  EXABOT_IMAGE_SOURCE_LIB="$<TARGET_FILE:exabot_image_source_component>")
add_dependencies(test_image_source_component exabot_image_source_component)
# The core (FrameSource and its parameter table), without DDS.
exabot_add_gtest(test_image_source_core SOURCES test_frame_source_core.cpp LIBS exabot_testkit_core exabot_image_source_core TIMEOUT 30)
# rate_hz changed at run time over the parameter service, on simulated time (the test kit's harness).
exabot_add_component_test(test_image_source_parameters SOURCES test_image_source_parameters.cpp
  LIBS ${OpenCV_LIBS} COMPONENTS exabot_image_source_component TIMEOUT 60)
target_compile_definitions(test_image_source_parameters PRIVATE
  EXABOT_IMAGE_SOURCE_LIB="$<TARGET_FILE:exabot_image_source_component>")
