# ASan + UBSan for the whole build when PICKPLACE_SANITIZE is on.
if(PICKPLACE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
  # g++ 12 reports uninitialised reads inside libstdc++'s <regex> once the code is instrumented
  # and optimised (the sanitised tests build at -O1: `make test-asan`). The main build, not
  # instrumented, keeps the warning as an error.
  add_compile_options(-Wno-maybe-uninitialized)
endif()
