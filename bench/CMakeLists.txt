# Benchmarks, side by side with orocos-kdl. Built on the distribution's flags (no -march=native):
# Debian's KDL crashes in its destructors when Eigen's alignment differs from its own.
find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pickplace_bench ${bench_sources})
target_include_directories(pickplace_bench PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/app
                           ${CMAKE_CURRENT_SOURCE_DIR} ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(pickplace_bench PRIVATE pickplace_lib benchmark::benchmark_main
                      ${orocos_kdl_LIBRARIES} nlohmann_json::nlohmann_json)
# route_bench.cpp: OMPL RRT-Connect + FCL, the peer of the router (OMPL's includes carry Eigen's).
target_include_directories(pickplace_bench SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(pickplace_bench PRIVATE ${PICKPLACE_OMPL_LIBRARY})

# studio_bench.cpp: the studio's POST /api/plan round trip needs app/studio and the web bundle.
if(PICKPLACE_BUILD_APPS)
  target_link_libraries(pickplace_bench PRIVATE pickplace_studio)
else()
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/studio_bench.cpp PROPERTIES HEADER_FILE_ONLY ON)
endif()

# collision_bench.cpp: our checker beside FCL on the same link poses, in the example post cell.
target_link_libraries(pickplace_bench PRIVATE fcl)
target_compile_definitions(pickplace_bench PRIVATE PICKPLACE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
