# The library's modules, one static library each, linked only downward in the order of the data
# flow (docs/architecture.md). PICKPLACE_LAYERS is the one list of what each module uses: the
# targets link by it, and cmake/check_layers.cmake fails the build on an include that goes up
# or sideways, so a new cycle cannot creep in.
set(PICKPLACE_LAYERS
    "core:"
    "robot:core"
    "kinematics:robot"
    "motion:kinematics"
    "collision:kinematics"
    "planning:motion,collision"
    "program:motion,collision,planning"
    "sim:program"
    "formats:sim"
    "viz:kinematics")

set(PICKPLACE_MODULES "")
foreach(entry IN LISTS PICKPLACE_LAYERS)
  string(REGEX REPLACE ":.*" "" module "${entry}")
  list(APPEND PICKPLACE_MODULES ${module})
endforeach()

# pickplace_module(NAME [PUBLIC libs...] [PRIVATE libs...] [SOURCES extra...]): the target
# pickplace_<NAME> (alias pickplace::<NAME>) from src/<NAME>/*.cpp, linked publicly to the
# modules PICKPLACE_LAYERS names for it and to the given libraries.
function(pickplace_module name)
  cmake_parse_arguments(arg "" "" "PUBLIC;PRIVATE;SOURCES" ${ARGN})
  set(uses "")
  foreach(entry IN LISTS PICKPLACE_LAYERS)
    if(entry MATCHES "^${name}:(.*)$")
      string(REPLACE "," ";" uses "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  list(TRANSFORM uses PREPEND pickplace_)
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(pickplace_${name} STATIC ${sources} ${arg_SOURCES})
  add_library(pickplace::${name} ALIAS pickplace_${name})
  set_target_properties(pickplace_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(pickplace_${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(pickplace_${name} PUBLIC ${uses} ${arg_PUBLIC} PRIVATE ${arg_PRIVATE})
  add_dependencies(pickplace_${name} pickplace_check_layers)
  pickplace_warnings(pickplace_${name})
endfunction()

string(REPLACE ";" "|" layers_arg "${PICKPLACE_LAYERS}")
add_custom_target(pickplace_check_layers
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} "-DLAYERS=${layers_arg}"
          -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake
  COMMENT "Checking the module layers" VERBATIM)
