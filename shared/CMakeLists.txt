# jig::core: the domain core. It must never link DDS: the boundary is enforced
# below by checking its link libraries.
file(GLOB JIG_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp)
add_library(jig_core ${JIG_CORE_SOURCES})
add_library(jig::core ALIAS jig_core)
target_include_directories(jig_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(jig_core PUBLIC Eigen3::Eigen)

if(JIG_CORE_ONLY)
  return()
endif()

# jig::robot: the robot model from URDF (kinematics, Jacobians, IK into TSRs).
file(GLOB JIG_ROBOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/robot/*.cpp)
if(JIG_ROBOT_SOURCES)
  add_library(jig_robot ${JIG_ROBOT_SOURCES})
  add_library(jig::robot ALIAS jig_robot)
  target_include_directories(jig_robot PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(jig_robot PUBLIC jig::core PRIVATE PkgConfig::URDFDOM)
endif()

# jig::world: scene files and the voxel world (OctoMap).
file(GLOB JIG_WORLD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/world/*.cpp)
if(JIG_WORLD_SOURCES)
  add_library(jig_world ${JIG_WORLD_SOURCES})
  add_library(jig::world ALIAS jig_world)
  target_include_directories(jig_world PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_include_directories(jig_world SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(jig_world PUBLIC jig::core ${OCTOMAP_LIBRARIES})
endif()

# jig::collision: FCL collision checking of the robot against itself and the world.
file(GLOB JIG_COLLISION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/collision/*.cpp)
if(JIG_COLLISION_SOURCES AND TARGET jig_robot AND TARGET jig_world)
  add_library(jig_collision ${JIG_COLLISION_SOURCES})
  add_library(jig::collision ALIAS jig_collision)
  target_include_directories(jig_collision PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(jig_collision PUBLIC jig::robot jig::world fcl)
endif()

# jig::dds: the DDS edge (participants, QoS, topics, conversions, fixture sharing).
file(GLOB JIG_DDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/dds/*.cpp)
add_library(jig_dds ${JIG_DDS_SOURCES})
add_library(jig::dds ALIAS jig_dds)
target_include_directories(jig_dds PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(jig_dds PUBLIC jig::core jig::idl fastrtps Threads::Threads)

# jig::planning: composite plan requests over fixtures (OMPL, FCL, IK).
file(GLOB JIG_PLANNING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/planning/*.cpp)
if(JIG_PLANNING_SOURCES AND TARGET jig_collision)
  add_library(jig_planning ${JIG_PLANNING_SOURCES})
  add_library(jig::planning ALIAS jig_planning)
  target_include_directories(jig_planning PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_include_directories(jig_planning SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})
  target_link_libraries(jig_planning PUBLIC jig::collision ${OMPL_LIBRARIES})
endif()

# jig::execution: the robot executor's core (simulated robot, controllers,
# segment queue and validation).
file(GLOB JIG_EXECUTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/execution/*.cpp)
if(JIG_EXECUTION_SOURCES AND TARGET jig_planning)
  add_library(jig_execution ${JIG_EXECUTION_SOURCES})
  add_library(jig::execution ALIAS jig_execution)
  target_include_directories(jig_execution PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(jig_execution PUBLIC jig::robot jig::world jig::core jig::planning)
endif()

# jig::mission: DRC task scenarios, their judging against the simulator's truth
# and the time breakdown of a run (no DDS).
file(GLOB JIG_MISSION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/mission/*.cpp)
if(JIG_MISSION_SOURCES AND TARGET jig_world)
  add_library(jig_mission ${JIG_MISSION_SOURCES})
  add_library(jig::mission ALIAS jig_mission)
  target_include_directories(jig_mission PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(jig_mission PUBLIC jig::world jig::core)
endif()

get_target_property(_core_libs jig_core LINK_LIBRARIES)
foreach(_lib IN LISTS _core_libs)
  if(_lib MATCHES "fastrtps|fastcdr|idl")
    message(FATAL_ERROR "jig::core must not link DDS (found ${_lib})")
  endif()
endforeach()
