# Interoperability with another DDS implementation: Cyclone DDS programs built at build time
# from jig's own IDL with Cyclone's idlc (apt cyclonedds-dev cyclonedds-tools). Without Cyclone
# DDS they are left out, and so is their test.
find_package(CycloneDDS QUIET CONFIG)
if(NOT CycloneDDS_FOUND)
  message(STATUS "Cyclone DDS not found (apt install cyclonedds-dev cyclonedds-tools): "
                 "jig-cyclone-fixtures and the Cyclone interoperability test are not built")
  set(JIG_HAVE_CYCLONE OFF PARENT_SCOPE)
  return()
endif()
set(JIG_HAVE_CYCLONE ON PARENT_SCOPE)
enable_language(C)

# Final structs (jig's types are final; idlc's default too, said here so it stays so).
idlc_generate(TARGET jig_cyclone_idl
  FILES ${PROJECT_SOURCE_DIR}/idl/fixture.idl ${PROJECT_SOURCE_DIR}/idl/geometry.idl
  INCLUDES ${PROJECT_SOURCE_DIR}/idl
  DEFAULT_EXTENSIBILITY final)

add_executable(jig-cyclone-fixtures cyclone/fixtures.cpp)
target_link_libraries(jig-cyclone-fixtures PRIVATE jig_cyclone_idl CycloneDDS::ddsc jig::core)
