# Installs the build into a temporary prefix and runs the installed CLI there, without RMPKIT_PLUGIN_PATH.
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX}
                RESULT_VARIABLE status OUTPUT_QUIET)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "cmake --install failed: ${status}")
endif()
set(ENV{RMPKIT_PLUGIN_PATH} "")
execute_process(COMMAND ${PREFIX}/bin/rmpkit plugins RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0 OR NOT out MATCHES "${PREFIX}/lib[^ ]*/rmpkit/plugins/rmpkit_damping.so")
  message(FATAL_ERROR "installed rmpkit plugins: status ${status}\n${out}\n${err}")
endif()
execute_process(COMMAND ${PREFIX}/bin/rmpkit run ${SOURCE_DIR}/configs/examples/panda_reach.yaml --out ${PREFIX}/run
                        --set simulation.duration=0.05 --quiet
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0 OR NOT EXISTS ${PREFIX}/run/summary.json)
  message(FATAL_ERROR "installed rmpkit run: status ${status}\n${out}\n${err}")
endif()
if(NOT EXISTS ${PREFIX}/share/rmpkit/rmpkit_plot.py)
  message(FATAL_ERROR "cmake --install did not install share/rmpkit/rmpkit_plot.py (rmpkit plot)")
endif()
file(REMOVE_RECURSE ${PREFIX})
message(STATUS "installed rmpkit found its plugins and ran")
