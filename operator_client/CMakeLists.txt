add_library(jig_client src/client.cpp src/command_line.cpp src/plan_commands.cpp
  src/robot_commands.cpp src/terminal.cpp)
add_library(jig::client ALIAS jig_client)
target_include_directories(jig_client PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(jig_client PUBLIC jig::dds jig::robot PRIVATE PkgConfig::LIBEDIT)

add_executable(jig src/main.cpp)
target_link_libraries(jig PRIVATE jig::client)
target_compile_definitions(jig PRIVATE JIG_DEFAULT_ROBOT="${PROJECT_SOURCE_DIR}/config/robots/chimp.urdf")
