# Fuzz targets (libFuzzer, clang only), built with -DJIG_FUZZ=ON by scripts/fuzz
# under AddressSanitizer and UndefinedBehaviorSanitizer. One target per parser of
# input that crosses a process boundary; each seed corpus is in corpus/TARGET/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "JIG_FUZZ needs clang (libFuzzer): CMAKE_CXX_COMPILER=clang++")
endif()
function(jig_fuzz_target name)
  add_executable(jig-fuzz-${name} ${name}_fuzz.cpp)
  target_link_libraries(jig-fuzz-${name} PRIVATE ${ARGN})
  target_link_options(jig-fuzz-${name} PRIVATE -fsanitize=fuzzer)
endfunction()
jig_fuzz_target(words jig::core)
jig_fuzz_target(plan jig::plan)
jig_fuzz_target(scene jig::world)
jig_fuzz_target(link jig::link)
