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

# jig::dds: the DDS edge (participants, QoS, topics, conversions, fixture sharing).
file(GLOB JIG_DDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/dds/*.cpp)
add_library(jig_dds ${JIG_DDS_SOURCES})
add_library(jig::dds ALIAS jig_dds)
target_include_directories(jig_dds PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(jig_dds PUBLIC jig::core jig::idl fastrtps Threads::Threads)

get_target_property(_core_libs jig_core LINK_LIBRARIES)
foreach(_lib IN LISTS _core_libs)
  if(_lib MATCHES "fastrtps|fastcdr|idl")
    message(FATAL_ERROR "jig::core must not link DDS (found ${_lib})")
  endif()
endforeach()
