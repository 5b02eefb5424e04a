# The studio's route tests: app/studio compiled into its own test executable (unit_tests does
# not link app/), with the web bundle when it was built.
file(GLOB studio_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/app/studio/*.cpp)
file(GLOB studio_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(studio_tests ${studio_test_sources} ${studio_sources} ${PICKPLACE_WEB_BUNDLE_CPP})
target_include_directories(studio_tests PRIVATE ${CMAKE_SOURCE_DIR}/app)
target_link_libraries(studio_tests PRIVATE pickplace_lib GTest::gtest_main nlohmann_json::nlohmann_json
                      yaml-cpp PkgConfig::HTTPLIB)
target_compile_definitions(studio_tests PRIVATE PICKPLACE_VERSION="${PROJECT_VERSION}")
pickplace_warnings(studio_tests)
gtest_discover_tests(studio_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS studio)
