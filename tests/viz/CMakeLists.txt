# Plots and the browser viewer (issue 8). Script tests run by ctest; artifacts (PNGs, screenshots,
# an exported viewer folder) land in <build>/test-artifacts/viz.
set(_viz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(_viz_fixtures ${_viz_dir}/fixtures)
set(_viz_artifacts ${PROJECT_BINARY_DIR}/test-artifacts/viz)
set(_viz_scene ${PROJECT_SOURCE_DIR}/environments/sand_pool.yaml)

# Debian's python3 with matplotlib (not the first python3 on PATH).
add_test(NAME viz_plots
  COMMAND /usr/bin/python3 ${_viz_dir}/plots_test.py --tools ${PROJECT_SOURCE_DIR}/tools
          --fixtures ${_viz_fixtures} --out ${_viz_artifacts}/plots)
set_tests_properties(viz_plots PROPERTIES TIMEOUT 120)

# The same plots of a real plan: `multiarm plan` on the sand pool's default problem.
add_test(NAME viz_plots_planned
  COMMAND /usr/bin/python3 ${_viz_dir}/plots_test.py --tools ${PROJECT_SOURCE_DIR}/tools
          --out ${_viz_artifacts}/planned --cli $<TARGET_FILE:multiarm_cli> --scene ${_viz_scene})
set_tests_properties(viz_plots_planned PROPERTIES TIMEOUT 300)

add_test(NAME viz_view_cli
  COMMAND /usr/bin/python3 ${_viz_dir}/view_cli_test.py --cli $<TARGET_FILE:multiarm_cli>
          --scene ${_viz_scene} --fixtures ${_viz_fixtures} --out ${_viz_artifacts}/cli)
set_tests_properties(viz_view_cli PROPERTIES TIMEOUT 60)

# The viewer's box-box distance against hand-computed cases (node, no browser).
add_test(NAME viz_viewer_distance COMMAND node ${_viz_dir}/distance_test.mjs)
set_tests_properties(viz_viewer_distance PROPERTIES TIMEOUT 60)

# Debian's Chromium, headless, driven by playwright-core from tools/viewer/node_modules. Never skipped:
# a missing browser or npm package is a failure that names tools/setup.sh.
add_test(NAME viz_viewer_browser
  COMMAND node ${_viz_dir}/viewer_test.mjs --cli $<TARGET_FILE:multiarm_cli> --scene ${_viz_scene}
          --fixtures ${_viz_fixtures} --artifacts ${_viz_artifacts}/browser
          --node-modules ${PROJECT_SOURCE_DIR}/tools/viewer/node_modules)
set_tests_properties(viz_viewer_browser PROPERTIES TIMEOUT 240)

# Python and the browser are not instrumented: tools/sanitizers.sh runs `ctest -LE no_sanitizer`.
set_tests_properties(viz_plots viz_plots_planned viz_view_cli viz_viewer_distance viz_viewer_browser
  PROPERTIES LABELS no_sanitizer)
