# The browser viewer of `multiarm view`: bundles tools/viewer/src (three.js + urdf-loader from
# tools/viewer/node_modules, installed by tools/setup.sh with `npm ci`) into <build>/viewer with esbuild,
# as one classic script, so that an exported folder also opens from disk. Included from src/cli.
set(MULTIARM_VIEWER_SOURCE_DIR ${PROJECT_SOURCE_DIR}/tools/viewer)
set(MULTIARM_VIEWER_DIR ${PROJECT_BINARY_DIR}/viewer)
set(_viewer_esbuild ${MULTIARM_VIEWER_SOURCE_DIR}/node_modules/.bin/esbuild)
set(_viewer_sources
  ${MULTIARM_VIEWER_SOURCE_DIR}/src/viewer.js
  ${MULTIARM_VIEWER_SOURCE_DIR}/src/distance.mjs)
set(_viewer_copied
  ${MULTIARM_VIEWER_SOURCE_DIR}/src/index.html
  ${MULTIARM_VIEWER_SOURCE_DIR}/src/viewer.css
  ${MULTIARM_VIEWER_SOURCE_DIR}/NOTICE.urdf-loader.txt)

if(EXISTS ${_viewer_esbuild} AND EXISTS ${MULTIARM_VIEWER_SOURCE_DIR}/node_modules/three/package.json
   AND EXISTS ${MULTIARM_VIEWER_SOURCE_DIR}/node_modules/urdf-loader/package.json)
  set(MULTIARM_VIEWER_AVAILABLE ON)
  add_custom_command(
    OUTPUT ${MULTIARM_VIEWER_DIR}/viewer.js
    COMMAND ${_viewer_esbuild} src/viewer.js --bundle --format=iife --minify --legal-comments=eof
            --log-level=warning --outfile=${MULTIARM_VIEWER_DIR}/viewer.js
    WORKING_DIRECTORY ${MULTIARM_VIEWER_SOURCE_DIR}
    DEPENDS ${_viewer_sources} ${MULTIARM_VIEWER_SOURCE_DIR}/package-lock.json
    COMMENT "Bundling the viewer page (esbuild)"
    VERBATIM)
  add_custom_command(
    OUTPUT ${MULTIARM_VIEWER_DIR}/index.html ${MULTIARM_VIEWER_DIR}/viewer.css
           ${MULTIARM_VIEWER_DIR}/NOTICE.urdf-loader.txt ${MULTIARM_VIEWER_DIR}/LICENSE.three.txt
    COMMAND ${CMAKE_COMMAND} -E make_directory ${MULTIARM_VIEWER_DIR}
    COMMAND ${CMAKE_COMMAND} -E copy ${_viewer_copied} ${MULTIARM_VIEWER_DIR}
    COMMAND ${CMAKE_COMMAND} -E copy ${MULTIARM_VIEWER_SOURCE_DIR}/node_modules/three/LICENSE
            ${MULTIARM_VIEWER_DIR}/LICENSE.three.txt
    DEPENDS ${_viewer_copied}
    VERBATIM)
  add_custom_target(multiarm_viewer ALL DEPENDS
    ${MULTIARM_VIEWER_DIR}/viewer.js ${MULTIARM_VIEWER_DIR}/index.html ${MULTIARM_VIEWER_DIR}/viewer.css
    ${MULTIARM_VIEWER_DIR}/NOTICE.urdf-loader.txt ${MULTIARM_VIEWER_DIR}/LICENSE.three.txt)
  add_dependencies(multiarm_cli multiarm_viewer)
  install(DIRECTORY ${MULTIARM_VIEWER_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/multiarm/viewer)
else()
  set(MULTIARM_VIEWER_AVAILABLE OFF)
  message(WARNING "tools/viewer/node_modules is missing: `multiarm view` will say the page is not built "
                  "and the browser test will fail. Run tools/setup.sh (npm ci), then re-run cmake.")
endif()

target_compile_definitions(multiarm_cli PRIVATE MULTIARM_VIEWER_BUILD_DIR="${MULTIARM_VIEWER_DIR}")
target_link_libraries(multiarm_cli PRIVATE Threads::Threads)
