include(GoogleTest)
file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(unit_tests ${unit_sources})
target_link_libraries(unit_tests PRIVATE pickplace_lib GTest::gtest_main nlohmann_json::nlohmann_json yaml-cpp)
target_include_directories(unit_tests PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/app)
target_compile_definitions(unit_tests PRIVATE PICKPLACE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
pickplace_warnings(unit_tests)
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# CLI end-to-end tests: each tests/cli/*.sh runs against the built binary.
if(PICKPLACE_BUILD_APPS)
  file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
  foreach(script ${cli_tests})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli.${name} COMMAND bash ${script})
    set_tests_properties(cli.${name} PROPERTIES LABELS cli ENVIRONMENT
      "PICKPLACE=$<TARGET_FILE:pickplace>;SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  endforeach()
endif()
