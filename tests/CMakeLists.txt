# Unit tests: no network, label "unit".
file(GLOB JIG_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/core/*_test.cpp)
add_executable(jig_core_tests ${JIG_CORE_TESTS})
target_link_libraries(jig_core_tests PRIVATE jig::core GTest::gtest_main)
gtest_discover_tests(jig_core_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)

file(GLOB JIG_DDS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/dds/*_test.cpp)
if(JIG_DDS_TESTS AND NOT JIG_CORE_ONLY)
  add_executable(jig_dds_tests ${JIG_DDS_TESTS})
  target_link_libraries(jig_dds_tests PRIVATE jig::dds GTest::gtest_main)
  gtest_discover_tests(jig_dds_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
endif()

if(NOT JIG_CORE_ONLY)
  file(GLOB JIG_CLIENT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/client/*_test.cpp)
  add_executable(jig_client_tests ${JIG_CLIENT_TESTS})
  target_link_libraries(jig_client_tests PRIVATE jig::client GTest::gtest_main)
  gtest_discover_tests(jig_client_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 30)
endif()

# One unit-test executable per component that exists.
foreach(_component robot world collision planning execution mission)
  file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${_component}/*_test.cpp)
  if(_tests AND TARGET jig_${_component} AND NOT JIG_CORE_ONLY)
    add_executable(jig_${_component}_tests ${_tests})
    target_link_libraries(jig_${_component}_tests PRIVATE jig::${_component} GTest::gtest_main)
    target_compile_definitions(jig_${_component}_tests PRIVATE
      JIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(jig_${_component}_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/conformance/CMakeLists.txt AND NOT JIG_CORE_ONLY)
  add_subdirectory(conformance)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt AND NOT JIG_CORE_ONLY AND TARGET jig-planner AND TARGET jig-executor)
  add_subdirectory(integration)
endif()
