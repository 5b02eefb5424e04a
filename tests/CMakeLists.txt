include(GoogleTest)
file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(unit_tests ${unit_sources})
target_link_libraries(unit_tests PRIVATE pickplace_lib GTest::gtest_main nlohmann_json::nlohmann_json yaml-cpp
                      fcl)  # fcl: the collision checker's reference (collision_fcl_reference_test)
target_include_directories(unit_tests PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/app)
# OMPL: the router's nearest-neighbour search against OMPL's own (joint_space_nearest_test).
target_include_directories(unit_tests SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(unit_tests PRIVATE ${PICKPLACE_OMPL_LIBRARY})
target_compile_definitions(unit_tests PRIVATE PICKPLACE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
pickplace_warnings(unit_tests)
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The module layers: the check passes on the tree and stops an upward or sideways include.
add_test(NAME build.layers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/build/layers_test.sh
         ${CMAKE_COMMAND} ${CMAKE_SOURCE_DIR} "${layers_arg}")
set_tests_properties(build.layers PROPERTIES LABELS build)

# CLI end-to-end tests: each tests/cli/*.sh runs against the built binary.
if(PICKPLACE_BUILD_APPS)
  file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
  list(FILTER cli_tests EXCLUDE REGEX "/lib\\.sh$")
  foreach(script ${cli_tests})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli.${name} COMMAND bash ${script})
    set_tests_properties(cli.${name} PROPERTIES LABELS cli ENVIRONMENT
      "PICKPLACE=$<TARGET_FILE:pickplace>;SOURCE_DIR=${CMAKE_SOURCE_DIR};BUILD_DIR=${CMAKE_BINARY_DIR}")
  endforeach()
  add_subdirectory(studio)
  # The page's model and rules without a browser (node's test runner): web/test/unit.
  find_program(NODE_EXECUTABLE node)
  if(NODE_EXECUTABLE)
    file(GLOB web_unit_tests CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/web/test/unit/*.test.mjs)
    add_test(NAME web.unit COMMAND ${NODE_EXECUTABLE} --test ${web_unit_tests})
    set_tests_properties(web.unit PROPERTIES LABELS web TIMEOUT 120)
  endif()
endif()
