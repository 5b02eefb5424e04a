# The studio's web bundle (web/dist, built by esbuild) embedded into the binary.
# When the bundle has not been built, an empty table is embedded and `serve` says so.
# GLOB_RECURSE with CONFIGURE_DEPENDS: the list is re-checked at every build, so a bundle built
# after configuring (scripts/build_web.sh runs before the build in the Makefile) is picked up.
file(GLOB_RECURSE web_files CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/web/dist/*)
set(PICKPLACE_WEB_BUNDLE_CPP ${CMAKE_BINARY_DIR}/generated/embedded_web.cpp)
pickplace_embed_files(OUT ${PICKPLACE_WEB_BUNDLE_CPP} SYMBOL webFiles BASE ${CMAKE_SOURCE_DIR}/web/dist
                      COMMENT "Embedding the web bundle" FILES ${web_files})
