# libFuzzer targets (clang only): the task-file, robot-file and URDF readers, the studio's request
# routes (Studio::handle), its HTTP head parser and the CLI's --batch lines. scripts/fuzz.sh builds and runs them; the
# seeds are in fuzz/corpus/<target>/.
set(PICKPLACE_FUZZ_TARGETS fuzz_task_file fuzz_robot_file fuzz_urdf fuzz_studio_request
                            fuzz_http_head)
foreach(target ${PICKPLACE_FUZZ_TARGETS})
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/${target}.cpp)
  target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR}/app)
  target_link_libraries(${target} PRIVATE pickplace_studio)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  pickplace_warnings(${target})
endforeach()
# The --batch lines: the CLI's own sources that answer them (no main).
add_executable(fuzz_batch_line ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_batch_line.cpp
               ${CMAKE_SOURCE_DIR}/app/cli/batch_lines.cpp
               ${CMAKE_SOURCE_DIR}/app/cli/kinematics_answers.cpp
               ${CMAKE_SOURCE_DIR}/app/cli/cli_util.cpp)
target_include_directories(fuzz_batch_line PRIVATE ${CMAKE_SOURCE_DIR}/app)
target_link_libraries(fuzz_batch_line PRIVATE pickplace_studio CLI11::CLI11)
target_link_options(fuzz_batch_line PRIVATE -fsanitize=fuzzer)
pickplace_warnings(fuzz_batch_line)
add_custom_target(fuzz_targets DEPENDS ${PICKPLACE_FUZZ_TARGETS} fuzz_batch_line)
