add_executable(jig-planner src/main.cpp src/planning_server.cpp)
target_link_libraries(jig-planner PRIVATE jig::planning jig::dds)
target_compile_definitions(jig-planner PRIVATE JIG_DEFAULT_ROBOT="${PROJECT_SOURCE_DIR}/config/robots/chimp.urdf")
