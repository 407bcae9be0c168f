# Browser and Node.js test plumbing shared by the operator page, the Foxglove bridge and the run
# report tests: the npm packages (fixture web_node, into ${EXABOT_NODE_WEB_DIR}) and cdp.mjs, a
# DevTools-protocol driver for headless Chromium. Tests that use them copy their .mjs files into
# ${EXABOT_NODE_WEB_DIR}, run them from there and declare FIXTURES_REQUIRED web_node.
file(MAKE_DIRECTORY ${EXABOT_NODE_WEB_DIR})
configure_file(cdp.mjs ${EXABOT_NODE_WEB_DIR}/cdp.mjs COPYONLY)
configure_file(cdp_selftest.mjs ${EXABOT_NODE_WEB_DIR}/cdp_selftest.mjs COPYONLY)
add_test(NAME web_npm_install COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/npm_setup.sh ${EXABOT_NODE_WEB_DIR})
set_tests_properties(web_npm_install PROPERTIES FIXTURES_SETUP web_node TIMEOUT 300 RESOURCE_LOCK npm_install)
add_test(NAME web_cdp_selftest COMMAND node cdp_selftest.mjs ${CMAKE_CURRENT_BINARY_DIR}/cdp_selftest.png
  WORKING_DIRECTORY ${EXABOT_NODE_WEB_DIR})
set_tests_properties(web_cdp_selftest PROPERTIES FIXTURES_REQUIRED web_node TIMEOUT 60)
