# Tests of robot_io (protocol, transports, drive core, firmware emulator, closed loops, fuzzers).
set(_libs exabot_robot_protocol exabot_robot_transport exabot_robot_drive exabot_robot_sim)
exabot_add_gtest(test_robot_protocol SOURCES test_protocol.cpp LIBS ${_libs} TIMEOUT 30)
exabot_add_gtest(test_robot_drive SOURCES test_drive.cpp LIBS exabot_testkit_core ${_libs} TIMEOUT 30)
exabot_add_gtest(test_robot_emulator SOURCES test_emulator.cpp LIBS exabot_testkit_core ${_libs} TIMEOUT 60)
exabot_add_gtest(test_robot_closed_loop_udp SOURCES test_closed_loop_udp.cpp LIBS ${_libs} TIMEOUT 60)
exabot_add_gtest(test_robot_closed_loop_serial SOURCES test_closed_loop_serial.cpp LIBS util ${_libs} TIMEOUT 60)

# Bounded libFuzzer runs on the committed seed corpus (new inputs go to the build tree).
if(EXABOT_CAN_FUZZ)
  foreach(fz telemetry deframer)
    set(_work ${PROJECT_BINARY_DIR}/fuzz_corpus/${fz})
    file(MAKE_DIRECTORY ${_work})
    add_test(NAME fuzz_${fz}
      COMMAND ${PROJECT_BINARY_DIR}/bin/fuzz_${fz} -max_total_time=${EXABOT_FUZZ_SECONDS}
              -rss_limit_mb=2048 -print_final_stats=1 ${_work} ${PROJECT_SOURCE_DIR}/robot_io/fuzz/corpus/${fz})
    set_tests_properties(fuzz_${fz} PROPERTIES TIMEOUT 120 LABELS fuzz)
  endforeach()
endif()

# Component tests (robot_io + sim_exabot shells with real Fast DDS participants), when built.
if(TARGET exabot_robot_io_component)
  add_subdirectory(component)
endif()
