# jig::executor_server: the executor's DDS side (commands, plans and fixtures in;
# robot state and status out), wired by jig-executor's main.
add_library(jig_executor_server src/executor_server.cpp src/executor_state.cpp
  src/simulated_executor.cpp src/teleprog_server.cpp)
add_library(jig::executor_server ALIAS jig_executor_server)
target_include_directories(jig_executor_server PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(jig_executor_server PUBLIC jig::execution jig::dds)

add_executable(jig-executor src/main.cpp)
target_link_libraries(jig-executor PRIVATE jig::executor_server)
target_compile_definitions(jig-executor PRIVATE JIG_DEFAULT_ROBOT="${PROJECT_SOURCE_DIR}/config/robots/chimp.urdf")
