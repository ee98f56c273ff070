# The WebAssembly decoder and the browser viewer (web/), when emscripten and
# Node are installed (.ci/install-deps.sh installs them, so CI runs these):
#   isoz_web_setup    fixture: builds web/ with emscripten, encodes the test streams (setup.sh)
#   isoz_wasm_decoder the JS API in Node against isoz-decode (check_wasm.mjs)
#   isoz_web_viewer   the page in headless Chromium (check_page.mjs; needs chromium and `npm ci` in web/)
find_program(ISOZ_EMXX em++)
find_program(ISOZ_NODE node)
find_program(ISOZ_CHROMIUM NAMES chromium chromium-browser)
if(NOT ISOZ_EMXX OR NOT ISOZ_NODE)
  message(STATUS "web tests: no em++ or node, skipped (.ci/install-deps.sh installs emscripten and nodejs)")
  return()
endif()
set(_isoz_web_work ${CMAKE_CURRENT_BINARY_DIR}/web_test)
add_test(NAME isoz_web_setup
         COMMAND ${CMAKE_CURRENT_LIST_DIR}/setup.sh ${CMAKE_SOURCE_DIR} ${_isoz_web_work} $<TARGET_FILE:isoz_cli>
                 ${ISOZ_SHARED_DATA})
set_tests_properties(isoz_web_setup PROPERTIES FIXTURES_SETUP isoz_web TIMEOUT 900)
add_test(NAME isoz_wasm_decoder
         COMMAND ${ISOZ_NODE} ${CMAKE_CURRENT_LIST_DIR}/check_wasm.mjs $<TARGET_FILE:isoz_decode> ${_isoz_web_work}/wasm/web
                 ${_isoz_web_work}/streams/eight.isoz ${_isoz_web_work}/streams/sphere.isozs)
set_tests_properties(isoz_wasm_decoder PROPERTIES FIXTURES_REQUIRED isoz_web TIMEOUT 300)
if(ISOZ_CHROMIUM)
  # Screenshots go to build/tests/web_artifacts/ (CI keeps them).
  add_test(NAME isoz_web_viewer
           COMMAND ${ISOZ_NODE} ${CMAKE_CURRENT_LIST_DIR}/check_page.mjs $<TARGET_FILE:isoz_decode> ${_isoz_web_work}/wasm/web
                   ${_isoz_web_work}/streams/eight.isoz ${_isoz_web_work}/streams/sphere.isozs
                   ${CMAKE_CURRENT_BINARY_DIR}/web_artifacts)
  set_tests_properties(isoz_web_viewer PROPERTIES FIXTURES_REQUIRED isoz_web TIMEOUT 300
                       ENVIRONMENT "ISOZ_CHROMIUM=${ISOZ_CHROMIUM}")
else()
  message(STATUS "web tests: no chromium, the viewer test is skipped (.ci/install-deps.sh installs it)")
endif()
