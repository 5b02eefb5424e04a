# The studio's web bundle (web/dist, built by esbuild) embedded into the binary.
# When the bundle has not been built, an empty table is embedded and `serve` says so.
# GLOB_RECURSE with CONFIGURE_DEPENDS: the list is re-checked at every build, so a bundle built
# after configuring (scripts/build_web.sh runs before the build in the Makefile) is picked up.
file(GLOB_RECURSE web_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/web/dist/*)
string(REPLACE ";" "|" web_files_joined "${web_files}")
set(PICKPLACE_WEB_BUNDLE_CPP ${CMAKE_BINARY_DIR}/generated/embedded_web.cpp)
add_custom_command(
  OUTPUT ${PICKPLACE_WEB_BUNDLE_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${PICKPLACE_WEB_BUNDLE_CPP} -DSYMBOL=webFiles
          -DBASE=${CMAKE_SOURCE_DIR}/web/dist "-DFILES=${web_files_joined}"
          -P ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${web_files} ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the web bundle" VERBATIM)
