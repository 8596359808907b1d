find_package(PkgConfig REQUIRED)
pkg_check_modules(ZMQ REQUIRED IMPORTED_TARGET libzmq)
find_package(OpenIGTLink REQUIRED PATHS /usr/lib/openigtlink)

add_executable(forcelink-bench main.cpp floor.cpp forcelink_cases.cpp peers.cpp)
target_link_libraries(forcelink-bench PRIVATE forcelink_master forcelink_slave CLI11::CLI11 nlohmann_json::nlohmann_json
                      PkgConfig::ZMQ ${OpenIGTLink_LIBRARIES} forcelink_warnings)
target_include_directories(forcelink-bench SYSTEM PRIVATE ${OpenIGTLink_INCLUDE_DIRS})
target_link_directories(forcelink-bench PRIVATE ${OpenIGTLink_LIBRARY_DIRS})
target_compile_definitions(forcelink-bench PRIVATE FORCELINK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(forcelink-bench forcelink-master forcelink-slave)

add_executable(forcelink-micro micro_bench.cpp)
target_link_libraries(forcelink-micro PRIVATE forcelink_master forcelink_slave benchmark::benchmark forcelink_warnings)
