# libFuzzer targets (clang only): the task-file and robot-file readers, the studio's request
# routes (Studio::handle) and its HTTP head parser. scripts/fuzz.sh builds and runs them; the
# seeds are in fuzz/corpus/<target>/.
set(PICKPLACE_FUZZ_TARGETS fuzz_task_file fuzz_robot_file fuzz_studio_request fuzz_http_head)
foreach(target ${PICKPLACE_FUZZ_TARGETS})
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/${target}.cpp)
  target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR}/app)
  target_link_libraries(${target} PRIVATE pickplace_studio)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  pickplace_warnings(${target})
endforeach()
add_custom_target(fuzz_targets DEPENDS ${PICKPLACE_FUZZ_TARGETS})
