add_library(jig_recorder src/recording.cpp src/recorded_topics.cpp src/recorder.cpp
  src/replayer.cpp src/timeline_analysis.cpp)
add_library(jig::recorder ALIAS jig_recorder)
target_include_directories(jig_recorder PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(jig_recorder PUBLIC jig::dds jig::mission jig::pictures SQLite::SQLite3)

add_executable(jig-recorder src/recorder_main.cpp)
target_link_libraries(jig-recorder PRIVATE jig::recorder)

add_executable(jig-replay src/replay_main.cpp)
target_link_libraries(jig-replay PRIVATE jig::recorder)

# jig-timeline: a recording's timeline picture, or the time breakdown of several runs.
add_executable(jig-timeline src/timeline_main.cpp)
target_link_libraries(jig-timeline PRIVATE jig::recorder)
target_compile_definitions(jig-timeline PRIVATE JIG_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
