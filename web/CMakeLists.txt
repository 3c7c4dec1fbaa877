# The page's WebAssembly module and the static site (docs/web.md), configured by emcmake from
# `make web` (the top-level CMakeLists.txt comes here when EMSCRIPTEN, after the simulation
# layer). Output: build-web/site/ = the page (web/page/), afsim_web.js + afsim_web.wasm, and
# uPlot from node_modules/ (scripts/install-deps.sh runs npm ci; nothing is fetched here).
add_executable(afsim_web binding/afsim_web.cpp)
target_link_libraries(afsim_web PRIVATE afsim_input afsim_simulation)
set(AFSIM_SITE_DIR "${CMAKE_BINARY_DIR}/site")
set_target_properties(afsim_web PROPERTIES SUFFIX ".js" RUNTIME_OUTPUT_DIRECTORY "${AFSIM_SITE_DIR}")
# -fexceptions: the loader's and the solver's errors are C++ exceptions (emscripten's JavaScript
# exception handling; Debian's emscripten 3.1.6 ships no wasm-exception libraries). MODULARIZE:
# createAfsim() in the page, in a worker and under Node (the test, tests/web/).
target_link_options(afsim_web PRIVATE --bind -fexceptions -sMODULARIZE=1
  -sEXPORT_NAME=createAfsim -sALLOW_MEMORY_GROWTH=1 -sENVIRONMENT=web,worker,node
  -sFILESYSTEM=0)

set(AFSIM_UPLOT_DIR "${CMAKE_SOURCE_DIR}/web/node_modules/uplot/dist")
file(GLOB AFSIM_PAGE_FILES CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/web/page/*")
set(AFSIM_SITE_FILES "")
foreach(f IN LISTS AFSIM_PAGE_FILES)
  get_filename_component(n "${f}" NAME)
  add_custom_command(OUTPUT "${AFSIM_SITE_DIR}/${n}" COMMAND ${CMAKE_COMMAND} -E copy "${f}"
    "${AFSIM_SITE_DIR}/${n}" DEPENDS "${f}" VERBATIM)
  list(APPEND AFSIM_SITE_FILES "${AFSIM_SITE_DIR}/${n}")
endforeach()
foreach(n uPlot.iife.min.js uPlot.min.css)
  if(NOT EXISTS "${AFSIM_UPLOT_DIR}/${n}")
    message(FATAL_ERROR "web: ${AFSIM_UPLOT_DIR}/${n} is missing: run scripts/install-deps.sh "
      "(it installs uPlot from package-lock.json with npm ci)")
  endif()
  add_custom_command(OUTPUT "${AFSIM_SITE_DIR}/${n}" COMMAND ${CMAKE_COMMAND} -E copy
    "${AFSIM_UPLOT_DIR}/${n}" "${AFSIM_SITE_DIR}/${n}" DEPENDS "${AFSIM_UPLOT_DIR}/${n}" VERBATIM)
  list(APPEND AFSIM_SITE_FILES "${AFSIM_SITE_DIR}/${n}")
endforeach()
add_custom_target(afsim_site ALL DEPENDS ${AFSIM_SITE_FILES})
