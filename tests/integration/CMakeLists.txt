# Integration tests: the real services (jig-world, jig-planner) and clients as
# separate processes over real DDS, each test on its own domain id.
add_executable(jig_integration_tests planning_service_test.cpp cli_test.cpp execution_test.cpp mission_test.cpp
  hand_test.cpp)
target_link_libraries(jig_integration_tests PRIVATE jig_test_harness jig::core GTest::gtest_main)
add_dependencies(jig_integration_tests jig jig-world jig-planner jig-store jig-executor jig-mission)

set(_integration_tests
  PlanningServiceAnswersEveryOperatorWithTaggedSegments
  ExecutablesRefuseBadInputClearly
  PlannedValveTurnRunsOnTheSimulatedRobot
  ExecutorRefusesASegmentWhoseFixtureMovedTooFar
  ASimulatedHandSnapsTheToolOntoAPointFixture)
set(_mission_tests
  ValveScenarioScoresFullPoints
  DoorScenarioScoresFullPoints
  DebrisScenarioScoresFullPoints
  WallScenarioScoresFullPoints
  TooLargeModelErrorStopsWithTheExecutorsReason)
set(_domain 140)
foreach(_t IN LISTS _integration_tests)
  add_test(NAME Integration.${_t} COMMAND jig_integration_tests --gtest_filter=IntegrationTest.${_t})
  set_tests_properties(Integration.${_t} PROPERTIES
    LABELS integration ENVIRONMENT "JIG_TEST_DOMAIN=${_domain}" TIMEOUT 180)
  math(EXPR _domain "${_domain} + 1")
endforeach()
set(_domain 160)
foreach(_t IN LISTS _mission_tests)
  add_test(NAME Mission.${_t} COMMAND jig_integration_tests --gtest_filter=MissionTest.${_t})
  set_tests_properties(Mission.${_t} PROPERTIES
    LABELS "integration;mission" ENVIRONMENT "JIG_TEST_DOMAIN=${_domain}" TIMEOUT 360)
  math(EXPR _domain "${_domain} + 1")
endforeach()
