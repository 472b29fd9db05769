add_library(jig_store src/fixture_db.cpp)
add_library(jig::store ALIAS jig_store)
target_include_directories(jig_store PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(jig_store PUBLIC jig::dds SQLite::SQLite3)

add_executable(jig-store src/main.cpp)
target_link_libraries(jig-store PRIVATE jig::store)
