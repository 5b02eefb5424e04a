# pickplace_embed_files(OUT file.cpp SYMBOL name BASE dir COMMENT text FILES a b ...): a custom
# command that turns the files into the C++ table `embedded::SYMBOL()` (formats/embedded_files.hpp)
# with paths relative to BASE, rebuilt when one of them changes (cmake/embed_files.cmake).
function(pickplace_embed_files)
  cmake_parse_arguments(arg "" "OUT;SYMBOL;BASE;COMMENT" "FILES" ${ARGN})
  string(REPLACE ";" "|" files_joined "${arg_FILES}")
  add_custom_command(
    OUTPUT ${arg_OUT}
    COMMAND ${CMAKE_COMMAND} -DOUT=${arg_OUT} -DSYMBOL=${arg_SYMBOL} -DBASE=${arg_BASE}
            "-DFILES=${files_joined}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
    DEPENDS ${arg_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
    COMMENT "${arg_COMMENT}" VERBATIM)
endfunction()
