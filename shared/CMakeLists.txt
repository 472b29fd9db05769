# The domain stack (core, plan, robot, world, collision, planning, execution,
# mission, guidance, teleprog) is plain C++: it builds and is tested with -DJIG_WITH_DDS=OFF, and the
# check at the end of this file fails the configure step if any of its targets
# links DDS, directly or through another target. jig::dds is the edge.

# jig_component(NAME [PUBLIC deps...] [PRIVATE deps...]): one library from
# src/NAME/*.cpp with the public headers of include/jig/NAME/, as jig::NAME.
function(jig_component name)
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(jig_${name} ${_sources})
  add_library(jig::${name} ALIAS jig_${name})
  target_include_directories(jig_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(jig_${name} ${ARGN})
endfunction()

# jig::core: poses, frames, fixtures and their kinds, the merge rule, text.
jig_component(core PUBLIC Eigen3::Eigen fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11)

# jig::plan: composite plan requests, their results (tagged segments) and the
# wizards that build requests from fixtures.
jig_component(plan PUBLIC jig::core)

# jig::robot: the robot model from URDF (kinematics, Jacobians, IK into TSRs).
jig_component(robot PUBLIC jig::core PRIVATE PkgConfig::URDFDOM tinyxml2::tinyxml2)

# jig::world: scene files and the voxel world (OctoMap).
jig_component(world PUBLIC jig::core ${OCTOMAP_LIBRARIES})
target_include_directories(jig_world SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})

# jig::collision: FCL collision checking of the robot against itself and the world.
jig_component(collision PUBLIC jig::robot jig::world fcl)

# jig::planning: composite plan requests over fixtures (OMPL, FCL, IK).
jig_component(planning PUBLIC jig::plan jig::collision ${OMPL_LIBRARIES})
target_include_directories(jig_planning SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})

# jig::execution: the robot executor's core (simulated robot, controllers,
# segment queue and validation). It runs plans; it does not make them.
jig_component(execution PUBLIC jig::plan jig::robot jig::collision jig::world jig::core)

# jig::mission: DRC task scenarios, their judging against the simulator's truth,
# the accounting of a run's time and its report.
jig_component(mission PUBLIC jig::plan jig::world jig::core)

# jig::link: the link profiles (the one table of them) and the experiment harness
# that shapes a link between two network namespaces (tc, and a TUN delay line).
# Plain C++ like the domain stack; it builds without DDS.
jig_component(link PUBLIC jig::core Threads::Threads)

# jig::guidance: synthetic fixtures that guide the operator's hand (clue forces,
# activation, snapping, command fixtures, the camera view, the hand and its devices).
jig_component(guidance PUBLIC jig::core)

# jig::teleprog: teleprogramming (Sayers and Paul): the symbolic command language with its
# expectations and compact encoding, labels, segmentation of the guided hand into commands,
# expectation checking, the cause table, the master station's history and recovery, and
# the remote site's executor on a simulated bolting site.
jig_component(teleprog PUBLIC jig::core)

# jig::pictures: the pictures people look at (a run's timeline, the time breakdown of runs),
# drawn with Cairo to PNG and SVG from plain models.
jig_component(pictures PUBLIC jig::mission PRIVATE PkgConfig::CAIRO)

# Every domain component is listed here, so the check below covers it.
set(JIG_DOMAIN_COMPONENTS
  core plan robot world collision planning execution mission link guidance pictures teleprog)
set(JIG_DOMAIN_COMPONENTS ${JIG_DOMAIN_COMPONENTS} PARENT_SCOPE)

if(JIG_WITH_DDS)
  # jig::dds: the DDS edge (participants, QoS, topics, conversions, channels, and
  # DDS Security: identities checked with OpenSSL before Fast DDS sees them).
  jig_component(dds PUBLIC jig::core jig::plan jig::link jig::teleprog jig::idl fastrtps
                Threads::Threads PRIVATE OpenSSL::Crypto tinyxml2::tinyxml2)
endif()

# The boundary: no domain target may reach DDS through any of its dependencies.
function(jig_check_no_dds target seen)
  get_target_property(_libs ${target} LINK_LIBRARIES)
  get_target_property(_ilibs ${target} INTERFACE_LINK_LIBRARIES)
  foreach(_lib IN LISTS _libs _ilibs)
    if(NOT _lib OR _lib IN_LIST seen)
      continue()
    endif()
    if(_lib MATCHES "fastrtps|fastcdr|fastdds|jig::idl|jig_idl|jig::dds|jig_dds")
      message(FATAL_ERROR "domain target ${target} must not link DDS (found ${_lib})")
    endif()
    list(APPEND seen ${_lib})
    if(TARGET ${_lib})
      get_target_property(_aliased ${_lib} ALIASED_TARGET)
      if(_aliased)
        jig_check_no_dds(${_aliased} "${seen}")
      else()
        jig_check_no_dds(${_lib} "${seen}")
      endif()
    endif()
  endforeach()
endfunction()
foreach(_component IN LISTS JIG_DOMAIN_COMPONENTS)
  jig_check_no_dds(jig_${_component} "")
endforeach()
