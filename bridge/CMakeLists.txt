# jig-bridge: a side's link gateway (jig::dds::Bridge): its processes on their own
# domain, one participant on the link.
add_executable(jig-bridge src/main.cpp)
target_link_libraries(jig-bridge PRIVATE jig::dds)
