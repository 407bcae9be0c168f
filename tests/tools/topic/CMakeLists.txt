# exabot_topic's verbs against a running composition (an exabot_executor child) and the DDS probe
# (exabot/testkit/dds_probe.hpp) in a claimed domain.
exabot_add_gtest(test_exabot_topic SOURCES test_topic.cpp LIBS exabot_testkit TIMEOUT 120)
target_compile_definitions(test_exabot_topic PRIVATE
  EXABOT_EXECUTOR="$<TARGET_FILE:exabot_executor>" EXABOT_TOPIC="$<TARGET_FILE:exabot_topic>")
add_dependencies(test_exabot_topic exabot_executor exabot_topic exabot_image_source_component exabot_cmd_mux_component)

# The CDR text layer alone (no DDS).
exabot_add_gtest(test_cdr_text SOURCES test_cdr_text.cpp LIBS exabot_cdr_text TIMEOUT 30)
