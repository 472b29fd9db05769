# Benchmarks: each prints JSON lines, the last one a summary (scripts/bench NAME).
add_library(jig_bench_util STATIC bench_util.cpp)
target_include_directories(jig_bench_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jig_bench_util PUBLIC Threads::Threads)

add_executable(jig-bench-propagation propagation_main.cpp)
target_link_libraries(jig-bench-propagation PRIVATE jig_bench_util jig::dds jig::idl jig::core)

add_executable(jig-bench-load load_main.cpp)
target_link_libraries(jig-bench-load PRIVATE jig_bench_util jig::dds jig::idl jig::core)
