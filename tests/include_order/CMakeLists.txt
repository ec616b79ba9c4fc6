# Include order (issue #13): every #include "multiarm/..." looks down the modules and, inside
# planning, down the layers; planning's namespaces nest like its folders
# (tools/check_include_order.py). The fixture holds one violation of each kind the checker
# knows, so the second test proves the checker fails on them.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME include_order
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_include_order.py ${PROJECT_SOURCE_DIR})
add_test(NAME include_order_fixture_fails
         COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_include_order.py
                 ${CMAKE_CURRENT_SOURCE_DIR}/fixture)
# Exit 1 with all seven violations of the fixture named (module, layer, strategy beside strategy,
# facade from below, OMPL below planning/ompl, an include loop, code in a namespace not its folder's).
set_tests_properties(include_order_fixture_fails PROPERTIES
  PASS_REGULAR_EXPRESSION "include order: 7 violation\\(s\\)")
