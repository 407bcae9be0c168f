# Generates C++ types and Fast DDS TopicDataTypes from the IDL files at build time
# (fastddsgen -typeros2 -cs: ROS 2 wire type names such as sensor_msgs::msg::dds_::Image_,
# classic CDR, no TypeObjects). Generated code lands in the build tree, never in git.
find_program(FASTDDSGEN fastddsgen REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)

set(EXABOT_IDL_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "IDL source tree")
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(GLOB_RECURSE all_idl CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.idl)
file(GLOB packages RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)

set(generated_sources "")
foreach(pkg IN LISTS packages)
  if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${pkg}/msg)
    continue()
  endif()
  file(GLOB pkg_idl CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${pkg}/msg/*.idl)
  set(outputs "")
  foreach(idl IN LISTS pkg_idl)
    get_filename_component(name ${idl} NAME_WE)
    set(tmp_dir ${CMAKE_CURRENT_BINARY_DIR}/tmp/${pkg}/${name})
    set(file_outputs "")
    set(copies "")
    foreach(suffix .h .cxx PubSubTypes.h PubSubTypes.cxx)
      list(APPEND file_outputs ${gen_dir}/${pkg}/msg/${name}${suffix})
      list(APPEND copies ${tmp_dir}/${name}${suffix})
    endforeach()
    # One fastddsgen run per file (it fails on several files that include each other), into a
    # scratch folder, since it also writes code for every included IDL: keep only this file's.
    add_custom_command(
      OUTPUT ${file_outputs}
      COMMAND ${CMAKE_COMMAND} -E rm -rf ${tmp_dir}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${tmp_dir} ${gen_dir}/${pkg}/msg
      COMMAND ${FASTDDSGEN} -typeros2 -cs -replace -I ${CMAKE_CURRENT_SOURCE_DIR} -d ${tmp_dir} ${idl} > ${tmp_dir}.log
      COMMAND ${CMAKE_COMMAND} -E copy ${copies} ${gen_dir}/${pkg}/msg/
      DEPENDS ${all_idl}
      COMMENT "fastddsgen: ${pkg}/msg/${name}.idl"
      VERBATIM)
    list(APPEND outputs ${file_outputs})
  endforeach()
  foreach(o IN LISTS outputs)
    if(o MATCHES "\\.cxx$")
      list(APPEND generated_sources ${o})
    endif()
  endforeach()
endforeach()

# One shared library so that every component and tool uses the same type code.
add_library(exabot_msgs SHARED ${generated_sources})
target_include_directories(exabot_msgs PUBLIC ${gen_dir})
target_link_libraries(exabot_msgs PUBLIC fastcdr fastrtps)
target_compile_features(exabot_msgs PUBLIC cxx_std_20)
# Generated code: our warning set is not applied to it.
target_compile_options(exabot_msgs PRIVATE -w)
