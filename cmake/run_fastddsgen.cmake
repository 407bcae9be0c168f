# cmake -DFASTDDSGEN=... -DIDL=... -DINCLUDE_DIR=... -DSCRATCH=... -DDEST=... -P run_fastddsgen.cmake
# Runs fastddsgen -typeros2 -cs on one IDL file in a private scratch folder, keeps only that
# file's four outputs (fastddsgen also writes code for every included IDL) and copies them to
# DEST. fastddsgen sometimes exits 0 without writing everything when several run at once: the
# outputs are checked and the run is retried, so a build never continues with missing code.
get_filename_component(name ${IDL} NAME_WE)
set(outputs ${name}.h ${name}.cxx ${name}PubSubTypes.h ${name}PubSubTypes.cxx)
set(ok FALSE)
foreach(attempt RANGE 1 3)
  file(REMOVE_RECURSE ${SCRATCH})
  file(MAKE_DIRECTORY ${SCRATCH}/out ${SCRATCH}/pp)
  execute_process(
    COMMAND ${FASTDDSGEN} -typeros2 -cs -replace -t ${SCRATCH}/pp -I ${INCLUDE_DIR} -d ${SCRATCH}/out ${IDL}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(ok TRUE)
  foreach(o IN LISTS outputs)
    if(NOT EXISTS ${SCRATCH}/out/${o})
      set(ok FALSE)
    endif()
  endforeach()
  if(rc EQUAL 0 AND ok)
    break()
  endif()
  set(ok FALSE)
  message(STATUS "fastddsgen ${IDL}: attempt ${attempt} failed (exit ${rc}); retrying\n${out}${err}")
endforeach()
if(NOT ok)
  message(FATAL_ERROR "fastddsgen failed on ${IDL}:\n${out}${err}")
endif()
file(MAKE_DIRECTORY ${DEST})
foreach(o IN LISTS outputs)
  file(COPY_FILE ${SCRATCH}/out/${o} ${DEST}/${o})
endforeach()
file(REMOVE_RECURSE ${SCRATCH})
