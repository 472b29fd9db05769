add_library(jig_client src/client.cpp src/command_line.cpp src/plan_commands.cpp
  src/robot_commands.cpp src/terminal.cpp src/hand_commands.cpp src/hand_session.cpp
  src/picture_commands.cpp src/teleprog_commands.cpp src/teleprog_session.cpp
  src/link_commands.cpp)
add_library(jig::client ALIAS jig_client)
target_include_directories(jig_client PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(jig_client PUBLIC jig::dds jig::robot jig::guidance jig::world jig::teleprog
  PRIVATE jig::pictures PkgConfig::LIBEDIT)
# A 3D mouse through spacenavd where libspnav is installed.
find_path(SPNAV_INCLUDE_DIR spnav.h)
find_library(SPNAV_LIBRARY spnav)
if(SPNAV_INCLUDE_DIR AND SPNAV_LIBRARY)
  target_compile_definitions(jig_client PRIVATE JIG_HAVE_SPNAV)
  target_link_libraries(jig_client PRIVATE ${SPNAV_LIBRARY})
else()
  message(STATUS "libspnav not found: jig's hand has no device=spacenav")
endif()

add_executable(jig src/main.cpp)
target_link_libraries(jig PRIVATE jig::client)
target_compile_definitions(jig PRIVATE JIG_DEFAULT_ROBOT="${PROJECT_SOURCE_DIR}/config/robots/chimp.urdf")
