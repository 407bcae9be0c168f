# robot_io: ExaBot protocol, transports, drive core and firmware emulator (middleware-free).
# The DDS component shell (robot_io/component/) is added separately.

exabot_add_library(exabot_robot_protocol
  SOURCES protocol/src/protocol.cpp protocol/src/framing.cpp
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/protocol/include)

exabot_add_library(exabot_robot_transport
  SOURCES transport/src/udp_transport.cpp transport/src/serial_transport.cpp transport/src/host_link.cpp
  PUBLIC_LIBS exabot_robot_protocol
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/transport/include)

exabot_add_library(exabot_robot_drive
  SOURCES drive/src/drive_config.cpp drive/src/kinematics.cpp drive/src/odometry.cpp
          drive/src/range_conversion.cpp drive/src/robot_driver.cpp
  PUBLIC_LIBS exabot_robot_protocol exabot_config
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/drive/include)

exabot_add_library(exabot_robot_sim
  SOURCES sim/src/motor_model.cpp sim/src/sim_world.cpp sim/src/firmware_emulator.cpp
          sim/src/firmware_ports.cpp
  PUBLIC_LIBS exabot_robot_drive exabot_robot_transport Threads::Threads
  PRIVATE_LIBS yaml-cpp
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/sim/include)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/component/CMakeLists.txt)
  add_subdirectory(component)
endif()

# libFuzzer targets (telemetry parser, RS232 deframer) need clang's -fsanitize=fuzzer. They are
# built by a custom command that calls clang++ directly on our sources, so the rest of the tree
# may use any compiler. ctest runs each for a bounded time on the committed seed corpus.
find_program(EXABOT_CLANGXX NAMES clang++ clang++-14)
set(EXABOT_FUZZ_SECONDS 15 CACHE STRING "Seconds each fuzzer runs under ctest")
if(EXABOT_CLANGXX)
  set(_probe_dir ${CMAKE_CURRENT_BINARY_DIR}/fuzz_probe)
  file(MAKE_DIRECTORY ${_probe_dir})
  file(WRITE ${_probe_dir}/probe.cpp
    "#include <cstddef>\n#include <cstdint>\nextern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n")
  execute_process(COMMAND ${EXABOT_CLANGXX} -std=c++20 -fsanitize=fuzzer,address,undefined ${_probe_dir}/probe.cpp
                          -o ${_probe_dir}/probe
                  RESULT_VARIABLE _probe_rc OUTPUT_QUIET ERROR_QUIET)
  if(_probe_rc EQUAL 0)
    set(EXABOT_CAN_FUZZ ON)
  endif()
endif()
set(EXABOT_CAN_FUZZ ${EXABOT_CAN_FUZZ} PARENT_SCOPE)
if(EXABOT_CAN_FUZZ)
  set(_proto_src ${CMAKE_CURRENT_SOURCE_DIR}/protocol/src/protocol.cpp ${CMAKE_CURRENT_SOURCE_DIR}/protocol/src/framing.cpp)
  foreach(fz fuzz_telemetry fuzz_deframer)
    set(_out ${PROJECT_BINARY_DIR}/bin/${fz})
    add_custom_command(OUTPUT ${_out}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/bin
      COMMAND ${EXABOT_CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined
              -fno-sanitize-recover=undefined
              -I${CMAKE_CURRENT_SOURCE_DIR}/protocol/include
              ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/${fz}.cpp ${_proto_src} -o ${_out}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/${fz}.cpp ${_proto_src}
              ${CMAKE_CURRENT_SOURCE_DIR}/protocol/include/exabot/robot_io/protocol.hpp
              ${CMAKE_CURRENT_SOURCE_DIR}/protocol/include/exabot/robot_io/framing.hpp
      COMMENT "libFuzzer target ${fz} (clang++ -fsanitize=fuzzer,address)")
    add_custom_target(${fz} ALL DEPENDS ${_out})
  endforeach()
endif()
