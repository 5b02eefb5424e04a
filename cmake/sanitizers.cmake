# ASan + UBSan for the whole build when PICKPLACE_SANITIZE is on. -O1, as the ASan documentation
# advises: the property tests run several times faster than at -O0 and every check stays.
if(PICKPLACE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
                      -O1)
  add_link_options(-fsanitize=address,undefined)
endif()
