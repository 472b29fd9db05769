# jig-world: publishes the voxel world of a scene file on the durable world-map topic.
add_executable(jig-world src/main.cpp src/world_server.cpp)
target_link_libraries(jig-world PRIVATE jig::world jig::dds)
