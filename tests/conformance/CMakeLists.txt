# Multi-process conformance tests over real DDS. Each test gets its own domain id
# (JIG_TEST_DOMAIN) so `ctest -j` runs them in parallel without cross-talk.
add_executable(jig-test-inject inject_main.cpp)
target_link_libraries(jig-test-inject PRIVATE jig::dds)

# Process and readiness helpers shared by the conformance and integration tests.
add_library(jig_test_harness STATIC harness.cpp readiness.cpp)
target_include_directories(jig_test_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jig_test_harness PUBLIC jig::dds)
target_compile_definitions(jig_test_harness PUBLIC
  JIG_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  JIG_TEST_WORK_DIR="${CMAKE_BINARY_DIR}/test-work"
  JIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(jig_conformance_tests conformance_test.cpp hostile_test.cpp)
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
  VoiceLoopReachesLateJoiners
  ALongVoiceLoopKeepsTheLatestLinesForLateJoiners
  ConcurrentAttachesThatMakeACycleAreUndoneTheSameEverywhere)
jig_add_dds_tests(jig_conformance_tests ConformanceTest Conformance 100 conformance 180
  ${_conformance_tests})
# A late joiner gets each fixture once, from its author or, once the author left, a relay.
jig_add_dds_tests(jig_conformance_tests ConformanceTest Conformance 227 conformance 180
  ALateJoinerGetsEachFixtureOnceFromTheAuthorOrOnceItLeftARelay)
# Unreadable samples (jig-test-inject --hostile) are dropped and what follows still arrives.
jig_add_dds_tests(jig_conformance_tests HostileTest Hostile 225 conformance 180
  AnUnknownEncapsulationIsDroppedAndTheNextSampleArrives
  ABadBooleanByteIsDroppedAndTheNextSampleArrives)
