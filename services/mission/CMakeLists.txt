# jig-mission: runs a DRC task end to end (services, simulated robot, operators),
# judges it against the simulator's truth and breaks its time down.
add_executable(jig-mission src/main.cpp src/mission_runner.cpp src/processes.cpp
  src/bolts_mission.cpp)
target_link_libraries(jig-mission PRIVATE jig::mission jig::link jig::dds jig::idl
  jig::teleprog)
target_compile_definitions(jig-mission PRIVATE JIG_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
# It runs jig-recorder and jig-timeline beside the services.
add_dependencies(jig-mission jig-recorder jig-timeline)
# The bolts scenario runs the remote site and a station.
add_dependencies(jig-mission jig jig-executor)
# A shaped link is crossed by one jig-bridge per side.
add_dependencies(jig-mission jig-bridge)
