# Multi-process conformance tests over real DDS. Each test gets its own domain id
# (JIG_TEST_DOMAIN) so `ctest -j` runs them in parallel without cross-talk.
add_executable(jig-test-inject inject_main.cpp)
target_link_libraries(jig-test-inject PRIVATE jig::dds)

# Process helpers shared by the conformance and integration tests.
add_library(jig_test_harness STATIC harness.cpp)
target_include_directories(jig_test_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jig_test_harness PUBLIC Threads::Threads nlohmann_json::nlohmann_json)
target_compile_definitions(jig_test_harness PUBLIC
  JIG_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  JIG_TEST_WORK_DIR="${CMAKE_BINARY_DIR}/test-work"
  JIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(jig_conformance_tests conformance_test.cpp)
target_link_libraries(jig_conformance_tests PRIVATE jig_test_harness GTest::gtest_main)
add_dependencies(jig_conformance_tests jig jig-store jig-test-inject)

set(_conformance_tests
  FourOperatorsEditingConcurrentlyConverge
  LateJoinerGetsEverythingFromTheStoreAlsoAfterItsRestart
  LateJoinerGetsFixturesFromWhoeverIsStillRunning
  ConcurrentEditsOfOneFixtureConvergeAndTheLoserIsTold
  TheLoserOfAConcurrentEditIsToldTheWinner
  DeleteBeatsAStaleWriteAndTheNameCanBeReused
  InvalidEditsAreRefusedAndChangeNoPeer
  ClientKilledMidEditLeavesTheOthersConsistent
  SimultaneousAutoNamedCreatesNeverCollide
  VoiceLoopReachesLateJoiners)
set(_domain 100)
foreach(_t IN LISTS _conformance_tests)
  add_test(NAME Conformance.${_t} COMMAND jig_conformance_tests --gtest_filter=ConformanceTest.${_t})
  set_tests_properties(Conformance.${_t} PROPERTIES
    LABELS conformance ENVIRONMENT "JIG_TEST_DOMAIN=${_domain}" TIMEOUT 180)
  math(EXPR _domain "${_domain} + 1")
endforeach()
