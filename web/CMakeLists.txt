# The viewer's page, share/rmpkit/viewer.html in the build tree: web/ copied into BUILD/web, its npm packages
# installed there by `npm ci` from package-lock.json (again only when the lock file changes), then bundled by
# build.mjs (esbuild). The source tree gets no node_modules. Needs node and npm (Debian's nodejs and npm).
find_program(RMPKIT_NODE NAMES node nodejs)
find_program(RMPKIT_NPM NAMES npm)
if(NOT RMPKIT_NODE OR NOT RMPKIT_NPM)
  message(WARNING "node or npm not found: the viewer (rmpkit view, rmpkit live --serve) is not built; "
                  "tools/install_dependencies.sh installs Debian's nodejs and npm")
  return()
endif()

set(web_build ${CMAKE_BINARY_DIR}/web)
file(MAKE_DIRECTORY ${web_build})
set(viewer_page ${CMAKE_BINARY_DIR}/share/rmpkit/viewer.html)
file(GLOB viewer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
file(GLOB viewer_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*)

add_custom_command(
  OUTPUT ${web_build}/node_modules/.rmpkit-installed
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${web_build}/
  COMMAND ${RMPKIT_NPM} ci --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${web_build}/node_modules/.rmpkit-installed
  WORKING_DIRECTORY ${web_build}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "npm ci: the viewer's packages (web/package-lock.json)"
  VERBATIM)

add_custom_command(
  OUTPUT ${viewer_page}
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/src ${web_build}/src
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/tests ${web_build}/tests
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${web_build}/
  COMMAND ${RMPKIT_NODE} ${web_build}/build.mjs ${CMAKE_BINARY_DIR}/share/rmpkit
  DEPENDS ${web_build}/node_modules/.rmpkit-installed ${viewer_sources} ${viewer_tests} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs
  COMMENT "Bundling the viewer: share/rmpkit/viewer.html"
  VERBATIM)
add_custom_target(rmpkit_viewer ALL DEPENDS ${viewer_page})
install(FILES ${viewer_page} DESTINATION ${CMAKE_INSTALL_DATADIR}/rmpkit)
set(RMPKIT_VIEWER_BUILT ON PARENT_SCOPE)

# The browser tests (Debian's Chromium through puppeteer-core) and the WebSocket's hostile-client test. Each runs
# the built rmpkit and writes into BUILD/web-tests/NAME; screenshots land in BUILD/web-tests/*/artifacts.
if(RMPKIT_BUILD_TESTS)
  foreach(test replay live websocket)
    if(test STREQUAL "replay")
      set(name "viewer: the replay of a run renders in Chromium, scrubs, plots and seeks")
    elseif(test STREQUAL "live")
      set(name "viewer: a live session driven from the page in Chromium raises the intended task's weight")
    else()
      set(name "viewer: the WebSocket survives hostile clients and counts every message it drops")
    endif()
    # The sanitizer build runs the WebSocket test (the server's C++ under ASan) and skips the two browser tests,
    # whose time goes to Chromium drawing (the plain build runs them); both builds list the same tests.
    if(RMPKIT_SANITIZE AND NOT test STREQUAL "websocket")
      add_test(NAME "${name}" COMMAND sh -c "echo 'skipped in the sanitizer build: the plain build runs it'; exit 77")
    else()
      add_test(NAME "${name}"
        COMMAND ${RMPKIT_NODE} ${web_build}/tests/${test}.test.mjs $<TARGET_FILE:rmpkit> ${PROJECT_SOURCE_DIR}
                ${CMAKE_BINARY_DIR}/web-tests/${test}
        WORKING_DIRECTORY ${web_build})
    endif()
    # Chromium's software rendering takes both cores while it draws.
    set_tests_properties("${name}" PROPERTIES TIMEOUT 300 PROCESSORS 2 SKIP_RETURN_CODE 77)
  endforeach()
endif()
