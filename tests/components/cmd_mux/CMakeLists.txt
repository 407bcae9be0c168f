# cmd_mux: the core without DDS, and the component over real Fast DDS (a claimed domain:
# exabot/testkit/test_domain.hpp; the probe: exabot/testkit/dds_probe.hpp).
exabot_add_gtest(test_cmd_mux_core SOURCES test_cmd_mux_core.cpp LIBS exabot_testkit_core exabot_cmd_mux_core TIMEOUT 30)
exabot_add_gtest(test_cmd_mux_component SOURCES test_cmd_mux_component.cpp LIBS exabot_testkit exabot_runtime TIMEOUT 60)
target_compile_definitions(test_cmd_mux_component PRIVATE EXABOT_CMD_MUX_LIB="$<TARGET_FILE:exabot_cmd_mux_component>")
add_dependencies(test_cmd_mux_component exabot_cmd_mux_component)
