# Unit tests: no network, label "unit". One executable per component; the
# domain components' tests build and pass with -DJIG_WITH_DDS=OFF.
set(_components ${JIG_DOMAIN_COMPONENTS})
if(JIG_WITH_DDS)
  list(APPEND _components dds client recorder)
endif()
foreach(_component IN LISTS _components)
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${_component}/*_test.cpp)
  if(NOT _tests)
    continue()
  endif()
  add_executable(jig_${_component}_tests ${_tests})
  target_include_directories(jig_${_component}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
  target_link_libraries(jig_${_component}_tests PRIVATE jig::${_component} GTest::gtest_main)
  target_compile_definitions(jig_${_component}_tests PRIVATE JIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(jig_${_component}_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endforeach()
# The pictures' tests read their PNGs back.
target_link_libraries(jig_pictures_tests PRIVATE PkgConfig::CAIRO)
if(JIG_WITH_DDS)
  target_link_libraries(jig_recorder_tests PRIVATE PkgConfig::CAIRO)
endif()
# Fixtures riding on a robot link are placed by the robot model's forward kinematics.
target_link_libraries(jig_guidance_tests PRIVATE jig::robot)
# The execution tests run segments that the real planner made.
target_link_libraries(jig_execution_tests PRIVATE jig::planning)

# jig_add_dds_tests(EXE SUITE NAME_PREFIX FIRST_DOMAIN LABELS TIMEOUT CASES...): one CTest
# test NAME_PREFIX.CASE per GoogleTest case SUITE.CASE of EXE, each on its own DDS
# domain id (JIG_TEST_DOMAIN, counting up from FIRST_DOMAIN) so `ctest -j` runs them
# in parallel without cross-talk.
function(jig_add_dds_tests exe suite prefix first_domain labels timeout)
  set(_domain ${first_domain})
  foreach(_t IN LISTS ARGN)
    add_test(NAME ${prefix}.${_t} COMMAND ${exe} --gtest_filter=${suite}.${_t})
    set_tests_properties(${prefix}.${_t} PROPERTIES
      LABELS "${labels}" ENVIRONMENT "JIG_TEST_DOMAIN=${_domain}" TIMEOUT ${timeout})
    # Two tests on one domain would hear each other under ctest -j: refuse at configure time.
    get_property(_owner GLOBAL PROPERTY JIG_TEST_DOMAIN_${_domain})
    if(_owner)
      message(FATAL_ERROR "DDS test domain ${_domain} is used by ${_owner} and ${prefix}.${_t}")
    endif()
    if(_domain GREATER 232)
      message(FATAL_ERROR "DDS test domain ${_domain} (${prefix}.${_t}) is above 232")
    endif()
    set_property(GLOBAL PROPERTY JIG_TEST_DOMAIN_${_domain} ${prefix}.${_t})
    math(EXPR _domain "${_domain} + 1")
  endforeach()
endfunction()

if(JIG_WITH_DDS)
  # scripts/pki refuses hostile --operators lists with their reason, writing nothing.
  add_test(NAME PkiTest.HostileOperatorListsAreRefused
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/pki/operators_test.sh)
  set_tests_properties(PkiTest.HostileOperatorListsAreRefused PROPERTIES
                       LABELS "unit;security" TIMEOUT 60)
  add_subdirectory(conformance)
  add_subdirectory(integration)
endif()
