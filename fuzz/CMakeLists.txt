# Fuzz targets (libFuzzer, clang only), built with -DJIG_FUZZ=ON by scripts/fuzz
# under AddressSanitizer and UndefinedBehaviorSanitizer. One target per parser of
# input that crosses a process boundary; each seed corpus is in corpus/TARGET/.
# The cdr target reads the generated IDL types, so it needs -DJIG_WITH_DDS=ON (it
# links jig::dds, which brings Fast CDR, the generated types and the conversions);
# the others need only the domain stack.
#
# Without JIG_FUZZ (the normal build, any compiler) each target is built with
# corpus_main.cpp instead of libFuzzer, and the test FuzzCorpus.TARGET feeds it every
# file of corpus/TARGET/: the seeds and every crash found stay checked by scripts/test.
if(JIG_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "JIG_FUZZ needs clang (libFuzzer): CMAKE_CXX_COMPILER=clang++")
endif()
function(jig_fuzz_target name)
  if(JIG_FUZZ)
    add_executable(jig-fuzz-${name} ${name}_fuzz.cpp)
    target_link_options(jig-fuzz-${name} PRIVATE -fsanitize=fuzzer)
    set(_exe jig-fuzz-${name})
  else()
    add_executable(jig_fuzz_corpus_${name} ${name}_fuzz.cpp corpus_main.cpp)
    set(_exe jig_fuzz_corpus_${name})
    add_test(NAME FuzzCorpus.${name}
             COMMAND ${_exe} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(FuzzCorpus.${name} PROPERTIES LABELS "unit;fuzz" TIMEOUT 60)
  endif()
  target_link_libraries(${_exe} PRIVATE ${ARGN})
  target_compile_definitions(${_exe} PRIVATE JIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()
jig_fuzz_target(words jig::core)
jig_fuzz_target(plan jig::plan)
jig_fuzz_target(scene jig::world)
jig_fuzz_target(link jig::link)
jig_fuzz_target(scenario jig::mission)
jig_fuzz_target(playbook jig::mission)
jig_fuzz_target(urdf jig::robot)
if(JIG_WITH_DDS)
  jig_fuzz_target(security jig::dds)
  jig_fuzz_target(cdr jig::dds jig::world)
endif()
