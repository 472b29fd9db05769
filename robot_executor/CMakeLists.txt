add_executable(jig-executor src/main.cpp)
target_link_libraries(jig-executor PRIVATE jig::execution jig::dds)
target_compile_definitions(jig-executor PRIVATE JIG_DEFAULT_ROBOT="${PROJECT_SOURCE_DIR}/config/robots/chimp.urdf")
