# The component test kit (executor/testkit) and the test printed in the top README's "Writing a
# component" (test_readme_component.cpp: keep the two equal).
exabot_add_component_test(test_readme_component SOURCES test_readme_component.cpp
                          COMPONENTS exabot_cmd_mux_component TIMEOUT 60)
exabot_add_component_test(test_testkit SOURCES test_testkit.cpp LIBS exabot_test_components_component TIMEOUT 60)
target_compile_definitions(test_testkit PRIVATE
  EXABOT_TEST_COMPONENTS_LIB="$<TARGET_FILE:exabot_test_components_component>")
