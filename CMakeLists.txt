cmake_minimum_required(VERSION 3.25)
project(pickplace VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(PICKPLACE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PICKPLACE_BUILD_BENCH "Build the benchmarks (needs orocos-kdl)" OFF)
option(PICKPLACE_BUILD_APPS "Build the pickplace command" ON)
option(PICKPLACE_FUZZ "Build the libFuzzer targets in fuzz/ (clang; scripts/fuzz.sh)" OFF)

include(cmake/warnings.cmake)
include(cmake/sanitizers.cmake)
if(PICKPLACE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT PICKPLACE_BUILD_APPS)
    message(FATAL_ERROR "PICKPLACE_FUZZ needs clang (CXX=clang++-14) and PICKPLACE_BUILD_APPS")
  endif()
  # Everything instrumented for coverage and checked by ASan and UBSan; the targets link
  # libFuzzer's main (fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(tl-expected REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(fcl 0.7 REQUIRED)  # Debian libfcl-dev: the imported target `fcl`
# Debian libompl-dev 1.5: variables, no imported target. Its include dirs carry Eigen's, so they
# go in as SYSTEM includes (strict warnings would flag Eigen's headers).
find_package(ompl 1.5 REQUIRED)
# OMPL_LIBRARIES lists libompl first, then Boost's development links, which libompl-dev does not
# install; libompl alone is linked (it brings its Boost libraries at run time).
list(GET OMPL_LIBRARIES 0 PICKPLACE_OMPL_LIBRARY)
find_package(assimp REQUIRED)  # Debian libassimp-dev: STL meshes of obstacles (assimp::assimp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

include(cmake/embedded.cmake)
# Robot files compiled in, so --robot NAME works from any folder.
file(GLOB robot_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/robots/*.yaml)
pickplace_embed_files(OUT ${CMAKE_BINARY_DIR}/generated/embedded_robots.cpp SYMBOL robotFiles
                      BASE ${CMAKE_SOURCE_DIR}/robots COMMENT "Embedding robot files"
                      FILES ${robot_files})
# The default program is examples/pick_place.yaml itself, compiled in the same way.
pickplace_embed_files(OUT ${CMAKE_BINARY_DIR}/generated/embedded_examples.cpp SYMBOL exampleFiles
                      BASE ${CMAKE_SOURCE_DIR}/examples COMMENT "Embedding the default program"
                      FILES ${CMAKE_SOURCE_DIR}/examples/pick_place.yaml)

include(cmake/modules.cmake)
pickplace_module(core PUBLIC Eigen3::Eigen tl::expected fmt::fmt)
# The public types hold fixed-size Eigen members, whose alignment follows the compiler's flags
# (16 bytes with SSE2, 32 with AVX, 64 with AVX-512): a client built with -march=native would
# see other layouts than the library. One alignment for everybody, carried to every client by
# the target (core/types.hpp refuses to compile with any other).
target_compile_definitions(pickplace_core PUBLIC EIGEN_MAX_STATIC_ALIGN_BYTES=16)
pickplace_module(robot)
pickplace_module(kinematics)
pickplace_module(motion)
pickplace_module(collision PRIVATE fcl)
pickplace_module(planning PRIVATE ${PICKPLACE_OMPL_LIBRARY})
target_include_directories(pickplace_planning SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
pickplace_module(program)
pickplace_module(sim)
pickplace_module(formats PUBLIC nlohmann_json::nlohmann_json PRIVATE yaml-cpp assimp::assimp
                 SOURCES ${CMAKE_BINARY_DIR}/generated/embedded_robots.cpp
                         ${CMAKE_BINARY_DIR}/generated/embedded_examples.cpp)
pickplace_module(viz)
# Everything at once, for programs that use the whole library.
add_library(pickplace_lib INTERFACE)
add_library(pickplace::pickplace ALIAS pickplace_lib)
set_target_properties(pickplace_lib PROPERTIES EXPORT_NAME pickplace)
list(TRANSFORM PICKPLACE_MODULES PREPEND pickplace_ OUTPUT_VARIABLE module_targets)
target_link_libraries(pickplace_lib INTERFACE ${module_targets})

if(PICKPLACE_BUILD_APPS)
  include(cmake/web_bundle.cmake)
  # The studio server and its embedded web bundle, compiled once for the CLI, the route tests
  # and the benchmarks.
  file(GLOB studio_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/app/studio/*.cpp)
  add_library(pickplace_studio STATIC ${studio_sources} ${PICKPLACE_WEB_BUNDLE_CPP})
  target_include_directories(pickplace_studio PUBLIC ${CMAKE_SOURCE_DIR}/app)
  target_link_libraries(pickplace_studio PUBLIC pickplace_lib nlohmann_json::nlohmann_json yaml-cpp
                        PkgConfig::HTTPLIB)
  target_compile_definitions(pickplace_studio PRIVATE PICKPLACE_VERSION="${PROJECT_VERSION}")
  pickplace_warnings(pickplace_studio)

  file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/app/cli/*.cpp)
  add_executable(pickplace ${app_sources})
  target_include_directories(pickplace PRIVATE ${CMAKE_SOURCE_DIR}/app)
  target_link_libraries(pickplace PRIVATE pickplace_studio CLI11::CLI11)
  target_compile_definitions(pickplace PRIVATE PICKPLACE_VERSION="${PROJECT_VERSION}")
  pickplace_warnings(pickplace)
endif()

include(cmake/install.cmake)

enable_testing()
add_subdirectory(tests)

if(PICKPLACE_FUZZ)
  add_subdirectory(fuzz)
endif()

if(PICKPLACE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
