# The studio's route tests, against the pickplace_studio library (unit_tests does not link app/).
file(GLOB studio_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(studio_tests ${studio_test_sources})
target_link_libraries(studio_tests PRIVATE pickplace_studio GTest::gtest_main)
target_compile_definitions(studio_tests PRIVATE PICKPLACE_VERSION="${PROJECT_VERSION}"
                                               PICKPLACE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
pickplace_warnings(studio_tests)
gtest_discover_tests(studio_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS studio)
