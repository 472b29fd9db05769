# jig-link: runs processes on both ends of a shaped link (network namespaces).
add_executable(jig-link src/main.cpp)
target_link_libraries(jig-link PRIVATE jig::link)
# --gateway on starts jig-bridge (built with DDS) on each side.
if(TARGET jig_dds)
  add_dependencies(jig-link jig-bridge)
endif()
