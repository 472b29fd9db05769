# Integration tests: the real services (jig-world, jig-planner) and clients as
# separate processes over real DDS, each test on its own domain id.
add_executable(jig_integration_tests planning_service_test.cpp cli_test.cpp execution_test.cpp mission_test.cpp
  hand_test.cpp terminal_test.cpp link_stats_test.cpp)
target_link_libraries(jig_integration_tests PRIVATE jig_test_harness jig::core jig::recorder
  GTest::gtest_main util)
add_dependencies(jig_integration_tests jig jig-world jig-planner jig-store jig-executor jig-mission
  jig-recorder jig-timeline jig-test-inject)

set(_integration_tests
  PlanningServiceAnswersEveryOperatorWithTaggedSegments
  ExecutablesRefuseBadInputClearly
  EveryExecutablesHelpFitsOneHundredColumns
  PlannedValveTurnRunsOnTheSimulatedRobot
  ExecutorRefusesASegmentWhoseFixtureMovedTooFar
  PlannerWithoutAWorldServiceRefusesUntilTheMapArrives
  ASimulatedHandSnapsTheToolOntoAPointFixture
  AFactOneOperatorSetsActivatesAnotherOperatorsFixture
  PressingThroughACommandSurfaceFiresItOnce
  AFixtureOnTheGripperMovesWithTheRobot
  TheInteractivePromptFollowsTheHandAndKeepsTheTypedLine
  BothEndsMeasureTheLinkAndCountItsBytesPerTopic

  TheInteractiveClientCompletesShowsRemoteEditsAndHandlesCtrlC
  TheInteractivePromptShowsPlanningAndSegmentProgress)
set(_mission_tests
  ValveScenarioScoresFullPoints
  DoorScenarioScoresFullPoints
  DebrisScenarioScoresFullPoints
  WallScenarioScoresFullPoints
  TooLargeModelErrorStopsWithTheExecutorsReason
  PeopleJoinWithThePrintedCommandAndCtrlCPrintsTheScore
  ValveScenarioScoresFullPointsWithAnotherModelError)
jig_add_dds_tests(jig_integration_tests IntegrationTest Integration 140 integration 180
  ${_integration_tests})
jig_add_dds_tests(jig_integration_tests MissionTest Mission 160 "integration;mission" 360
  ${_mission_tests})
# The hose scenario on its own domains, clear of the list above as it grows.
jig_add_dds_tests(jig_integration_tests MissionTest Mission 173 "integration;mission" 360
  HoseScenarioScoresFullPoints
  HoseScenarioScoresFullPointsWithAnotherModelError)
# The push door with another model error, on its own domain (166 is the list's last).
jig_add_dds_tests(jig_integration_tests MissionTest Mission 167 "integration;mission" 360
  DoorScenarioScoresFullPointsWithAnotherModelError)
# A planner that aborts mid-task is started again.
jig_add_dds_tests(jig_integration_tests MissionTest Mission 168 "integration;mission" 360
  APlannerThatAbortsIsStartedAgainAndTheTaskEndsWithFullPoints)
# The pull doors, on their own domains.
jig_add_dds_tests(jig_integration_tests MissionTest Mission 175 "integration;mission" 360
  DoorPullScenarioScoresFullPoints
  DoorSpringScenarioScoresFullPoints)

# The link harness: real namespaces, veth, tc and the delay line (label "link";
# each test skips, saying why, where namespaces cannot be made).
add_executable(jig_link_harness_tests link_test.cpp)
target_link_libraries(jig_link_harness_tests PRIVATE jig_test_harness jig::link GTest::gtest_main)
add_dependencies(jig_link_harness_tests jig-link jig jig-world jig-planner jig-executor
  jig-mission jig-bridge)
gtest_discover_tests(jig_link_harness_tests PROPERTIES LABELS link TIMEOUT 120 DISCOVERY_TIMEOUT 60)

# jig-bridge's relay on the loopback: each case on its domain and the next two (side B's
# own domain and the bridges' link domain), claimed here so that no other test takes them.
add_executable(jig_bridge_tests bridge_test.cpp)
target_link_libraries(jig_bridge_tests PRIVATE jig_test_harness jig::dds GTest::gtest_main)
jig_add_dds_tests(jig_bridge_tests BridgeTest Bridge 187 integration 120
  RelaysBothWaysWithoutLoopsOrLossAndServesLateJoiners)
jig_add_dds_tests(jig_bridge_tests BridgeTest Bridge 190 integration 120
  DecimatesRobotStateTowardsTheLinkOnlyAndSendsTheLastOne)
foreach(_d 188 189 191 192)
  set_property(GLOBAL PROPERTY JIG_TEST_DOMAIN_${_d} "Bridge (side B and link domains)")
endforeach()

# DDS Security across the drc-bad link: the handshake, a fixture edit and a plan round trip
# (labels "link" and "security"; skips, saying why, without namespaces). Not registered
# while its case is disabled (the clients' fixtures do not cross yet; see the test); to
# register it: jig_add_dds_tests(jig_secure_link_tests SecureLinkTest SecureLink 112
# "link;security" 300 HandshakeFixtureEditsAndPlansCrossADrcBadLink).
add_executable(jig_secure_link_tests secure_link_test.cpp)
target_link_libraries(jig_secure_link_tests PRIVATE jig_test_harness jig::link GTest::gtest_main)
add_dependencies(jig_secure_link_tests jig jig-world jig-planner jig-executor)

# Recording and replay: jig-recorder and jig-replay with real clients.
add_executable(jig_recording_tests recording_test.cpp)
target_link_libraries(jig_recording_tests PRIVATE jig_test_harness jig::recorder GTest::gtest_main)
add_dependencies(jig_recording_tests jig jig-recorder jig-replay)
jig_add_dds_tests(jig_recording_tests RecordingTest Recording 185 integration 180
  ARecordedSessionReplaysOntoAnEmptyDomain
  BadRecordingsAndOptionsAreRefusedWithTheReason)

# DDS Security: a PKI from scripts/pki, the store, the executor and clients of every
# role, a participant of another CA and a capture of the loopback.
add_executable(jig_security_tests security_test.cpp)
target_link_libraries(jig_security_tests PRIVATE jig_test_harness GTest::gtest_main)
add_dependencies(jig_security_tests jig jig-store jig-executor jig-test-inject)
jig_add_dds_tests(jig_security_tests SecurityTest Security 205 "integration;security" 180
  EachRoleWritesOnlyWhatItMayAndARefusalIsClear
  AParticipantOfAnotherCaSeesNoFixtureAndCannotInjectOne
  NoFixtureNameCrossesTheWireInClear
  RefusedCertificatesAreNamedBeforeAnythingStarts)

# Crashes mid-task: jig-executor, jig-planner, jig-world, jig-store and a client killed
# (SIGKILL) at a bad moment and started again while the others go on.
add_executable(jig_fault_tests fault_test.cpp)
target_link_libraries(jig_fault_tests PRIVATE jig_test_harness GTest::gtest_main)
add_dependencies(jig_fault_tests jig jig-store jig-world jig-planner jig-executor)
jig_add_dds_tests(jig_fault_tests FaultTest Fault 170 "integration;faults" 300
  ExecutorKilledMidSegmentRunsNoSegmentTwiceAndTheTaskEnds
  PlannerKilledWhilePlanningAnswersOnceAfterItsRestart
  StoreWorldAndClientKilledLoseNoFixture)

# Scene pictures: a plan of the real planner drawn by a client, checked by its pixels.
add_executable(jig_picture_tests picture_test.cpp)
target_link_libraries(jig_picture_tests PRIVATE jig_test_harness jig::pictures PkgConfig::CAIRO
  GTest::gtest_main)
add_dependencies(jig_picture_tests jig jig-world jig-planner jig-executor)
jig_add_dds_tests(jig_picture_tests IntegrationTest Pictures 215 integration 180
  PlanRenderDrawsTheWorldFixturesRobotAndGripperPath)

# Interoperability: a Cyclone DDS program built from the same IDL and jig clients, both ways.
if(JIG_HAVE_CYCLONE)
  add_executable(jig_cyclone_tests cyclone_test.cpp)
  target_link_libraries(jig_cyclone_tests PRIVATE jig_test_harness GTest::gtest_main)
  add_dependencies(jig_cyclone_tests jig jig-cyclone-fixtures)
  jig_add_dds_tests(jig_cyclone_tests CycloneTest Cyclone 217 integration 120
    ACycloneReaderDecodesAFixtureAJigClientCreates
    ACycloneWritersFixtureReachesAJigClient)
else()
  message(STATUS "Cyclone DDS not found: the Cyclone interoperability tests are not built")
endif()
# Teleprogramming: jig-executor --teleprog and a station, on loopback and across the
# acoustic link (label "link"; skips, saying why, without namespaces).
add_executable(jig_teleprog_dds_tests teleprog_test.cpp)
target_link_libraries(jig_teleprog_dds_tests PRIVATE jig_test_harness jig::dds jig::link
  GTest::gtest_main)
add_dependencies(jig_teleprog_dds_tests jig jig-executor)
jig_add_dds_tests(jig_teleprog_dds_tests TeleprogTest Teleprog 229 integration 60
  ADuplicateCommandDeliveryNeverMovesTheRobotTwice)
# The bolting task across the acoustic link takes one to two minutes of 10 kbit/s and 5 s
# each way (its script gives up after 210 s).
jig_add_dds_tests(jig_teleprog_dds_tests TeleprogTest Teleprog 230 "integration;link" 400
  TheBoltsTaskAcrossTheAcousticLinkDetectsAndRecoversTheError)
# The same with 15 % of the packets lost: lost commands are sent again, duplicates run once.
jig_add_dds_tests(jig_teleprog_dds_tests TeleprogTest Teleprog 219 "integration;link" 400
  ALostCommandIsSentAgainAndADuplicateNeverRunsTwiceAcrossALossyLink)
