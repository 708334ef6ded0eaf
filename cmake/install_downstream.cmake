# The package end to end (issue 16): `cmake --install` of this build into a fresh prefix, a
# downstream project built against it with find_package(msdm), and the installed tools run from
# a folder with no inputs of its own (they find the shipped cases and suites in share/msdm).
# Invoked by ctest with -DBUILD=<build dir> -DSRC=<source dir> -DOUT=<scratch>.
file(REMOVE_RECURSE ${OUT})
set(P ${OUT}/prefix)
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${P}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc}): ${err}")
endif()
foreach(f bin/msdm bin/msdm-fem bin/msdm-validate include/msdm/g65_case.hpp
          include/msdm_validation/wear_suite.hpp lib/libmsdm_core.a lib/cmake/msdm/msdmConfig.cmake
          share/msdm/cases/materials.toml share/msdm/validation/wear_suite.toml
          share/msdm/validation/figures.toml share/doc/msdm/README.md share/doc/msdm/outputs.md)
  if(NOT EXISTS ${P}/${f})
    message(FATAL_ERROR "the install has no ${f}")
  endif()
endforeach()

# A downstream project: configure, build, run.
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SRC}/cmake/downstream -B ${OUT}/downstream
                        -DCMAKE_PREFIX_PATH=${P} -DCMAKE_BUILD_TYPE=Release
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "find_package(msdm) downstream failed (${rc}):\n${out}${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${OUT}/downstream -j2
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the downstream build failed (${rc}):\n${out}${err}")
endif()
execute_process(COMMAND ${OUT}/downstream/downstream RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 0 OR NOT out MATCHES "24 runs")
  message(FATAL_ERROR "the downstream program failed (${rc}): ${out}")
endif()
message(STATUS "downstream: ${out}")

# The installed tools from an empty folder: the shipped inputs are found in share/msdm.
set(E ${OUT}/elsewhere)
file(MAKE_DIRECTORY ${E})
foreach(cmd "msdm;calibrate;D2" "msdm;check;cases/g65/single_D2.toml"
            "msdm-fem;--version" "msdm-validate;--version")
  list(GET cmd 0 tool)
  list(SUBLIST cmd 1 -1 args)
  execute_process(COMMAND ${P}/bin/${tool} ${args} WORKING_DIRECTORY ${E}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "installed `${tool} ${args}` from an empty folder exited ${rc}:\n${out}${err}")
  endif()
endforeach()
# msdm-validate's default figure suite, from the empty folder: one cheap figure (4-4, a
# microstructure map) runs and writes figures.md.
execute_process(COMMAND ${P}/bin/msdm-validate figures 4-4 --out ${E}/fig --quiet
                WORKING_DIRECTORY ${E} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
# Without a display the figure is written without its PNG and the exit code says so (1).
set(no_display OFF)
if(rc EQUAL 1 AND "${out}${err}" MATCHES "no X display")
  set(no_display ON)
endif()
if(NOT (rc EQUAL 0 OR no_display) OR NOT EXISTS ${E}/fig/figures.md)
  message(FATAL_ERROR "installed msdm-validate figures 4-4 from an empty folder exited ${rc}:\n${out}${err}")
endif()
message(STATUS "installed tools ran from ${E}")
