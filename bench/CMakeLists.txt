# Benchmarks: each prints JSON lines, the last one a summary (scripts/bench NAME).
add_library(jig_bench_util STATIC bench_util.cpp)
target_include_directories(jig_bench_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(jig_bench_util PUBLIC jig::core Threads::Threads nlohmann_json::nlohmann_json)

# The benchmarks' own wire type (the bare baseline pair), kept out of jig::idl.
jig_idl_library(jig_bench_idl ${CMAKE_CURRENT_SOURCE_DIR}/bench.idl)

add_executable(jig-bench-propagation propagation_main.cpp)
target_link_libraries(jig-bench-propagation PRIVATE jig_bench_util jig_bench_idl jig::dds jig::idl jig::core)

add_executable(jig-bench-security security_main.cpp)
target_link_libraries(jig-bench-security PRIVATE jig_bench_util jig::dds jig::link jig::core)
target_compile_definitions(jig-bench-security PRIVATE JIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(jig-bench-security jig-bench-propagation)

add_executable(jig-bench-load load_main.cpp)
target_link_libraries(jig-bench-load PRIVATE jig_bench_util jig::dds jig::idl jig::core)
target_compile_definitions(jig-bench-load PRIVATE JIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# It runs a real jig-executor beside the operators.
add_dependencies(jig-bench-load jig-executor)

if(TARGET jig::planning AND TARGET jig::world)
  add_executable(jig-bench-planning planning_main.cpp)
  target_link_libraries(jig-bench-planning PRIVATE jig_bench_util jig::planning jig::world jig::core)
  target_compile_definitions(jig-bench-planning PRIVATE JIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

if(TARGET jig::execution)
  add_executable(jig-bench-executor executor_main.cpp)
  target_link_libraries(jig-bench-executor PRIVATE jig_bench_util jig::execution jig::planning)
  target_compile_definitions(jig-bench-executor PRIVATE JIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

if(TARGET jig-mission)
  add_executable(jig-bench-tasks tasks_main.cpp)
  target_link_libraries(jig-bench-tasks PRIVATE jig_bench_util jig::core)
  add_dependencies(jig-bench-tasks jig-mission)
  add_executable(jig-bench-faults faults_main.cpp)
  target_link_libraries(jig-bench-faults PRIVATE jig_bench_util jig::core)
  add_dependencies(jig-bench-faults jig-mission)
endif()

if(TARGET jig::link)
  # Processes in a shaped link's namespaces, for the link benchmarks.
  add_library(jig_bench_link STATIC link_process.cpp)
  target_link_libraries(jig_bench_link PUBLIC jig_bench_util jig::link)
endif()
if(TARGET jig-executor)
  add_executable(jig-bench-links links_main.cpp)
  target_link_libraries(jig-bench-links PRIVATE jig_bench_util jig_bench_link jig::link jig::core nlohmann_json::nlohmann_json)
  target_compile_definitions(jig-bench-links PRIVATE JIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(jig-bench-links jig jig-world jig-planner jig-executor jig-store jig-bridge
    jig-mission)
endif()
if(TARGET jig::guidance)
  add_executable(jig-bench-guidance guidance_main.cpp)
  target_link_libraries(jig-bench-guidance PRIVATE jig_bench_util jig::guidance jig::core)
endif()
# scripts/bench teleprogramming: the bolting task across the real acoustic link
# (teleprogramming_link_main.cpp); --modelled runs the simulated-time model, which also
# builds without DDS.
if(TARGET jig::teleprog)
  add_executable(jig-bench-teleprogramming-model teleprogramming_model_main.cpp)
  target_link_libraries(jig-bench-teleprogramming-model PRIVATE jig_bench_util jig::teleprog
                        jig::link jig::core nlohmann_json::nlohmann_json)
endif()
if(TARGET jig-executor AND TARGET jig)
  add_executable(jig-bench-teleprogramming teleprogramming_link_main.cpp)
  target_link_libraries(jig-bench-teleprogramming PRIVATE jig_bench_util jig_bench_link jig::link
                        jig::dds jig::core nlohmann_json::nlohmann_json)
  target_compile_definitions(jig-bench-teleprogramming PRIVATE
                             JIG_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  add_dependencies(jig-bench-teleprogramming jig jig-executor jig-bench-teleprogramming-model)
endif()
