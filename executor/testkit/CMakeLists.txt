# The component test kit (headers exabot/testkit/*.hpp): what this tree's own tests use, public so
# that a user tests a component of their own the same way (README: "Writing a component").
#   exabot_testkit_core  no DDS: claim_domain, child processes, a program in a pseudo-terminal,
#                        waits with timeouts, the parameter-table sweep (GoogleTest). For core tests.
#   exabot_testkit       + the DDS probe and the in-process executor harness (exabot_runtime).
# exabot_add_component_test() (cmake/ExabotHelpers.cmake) links exabot_testkit.
add_library(exabot_testkit_core INTERFACE)
target_include_directories(exabot_testkit_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(exabot_testkit_core INTERFACE exabot_config GTest::gtest Threads::Threads util)
target_compile_features(exabot_testkit_core INTERFACE cxx_std_20)

add_library(exabot_testkit INTERFACE)
target_link_libraries(exabot_testkit INTERFACE exabot_testkit_core exabot_runtime)

# exabot_with_test_domain COMMAND...: runs a command that ctest starts directly in a DDS domain
# claimed from the tests' pool (exabot/testkit/test_domain.hpp), never a fixed ROS_DOMAIN_ID.
add_executable(exabot_with_test_domain src/with_test_domain.cpp)
target_include_directories(exabot_with_test_domain PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(exabot_with_test_domain PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
exabot_target_defaults(exabot_with_test_domain)
