# The benchmark's peers are optional: without ZeroMQ, OpenIGTLink or Google Benchmark the build still works
# and forcelink-bench says which peer it skipped and why.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(ZMQ QUIET IMPORTED_TARGET libzmq)
endif()
find_package(OpenIGTLink QUIET PATHS /usr/lib/openigtlink)

add_executable(forcelink-bench main.cpp floor.cpp forcelink_cases.cpp kernel_counts.cpp peers.cpp)
target_link_libraries(forcelink-bench PRIVATE forcelink_master forcelink_slave forcelink_view CLI11::CLI11 nlohmann_json::nlohmann_json
                      forcelink_warnings)
add_dependencies(forcelink-bench forcelink-master forcelink-slave)
if(ZMQ_FOUND)
  target_sources(forcelink-bench PRIVATE peer_zeromq.cpp)
  target_link_libraries(forcelink-bench PRIVATE PkgConfig::ZMQ)
  target_compile_definitions(forcelink-bench PRIVATE FORCELINK_HAVE_ZEROMQ)
else()
  message(STATUS "forcelink-bench: ZeroMQ not found; its peer will be skipped")
endif()
if(OpenIGTLink_FOUND)
  target_sources(forcelink-bench PRIVATE peer_openigtlink.cpp)
  target_link_libraries(forcelink-bench PRIVATE ${OpenIGTLink_LIBRARIES})
  target_include_directories(forcelink-bench SYSTEM PRIVATE ${OpenIGTLink_INCLUDE_DIRS})
  target_link_directories(forcelink-bench PRIVATE ${OpenIGTLink_LIBRARY_DIRS})
  target_compile_definitions(forcelink-bench PRIVATE FORCELINK_HAVE_OPENIGTLINK)
else()
  message(STATUS "forcelink-bench: OpenIGTLink not found; its peer will be skipped")
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(forcelink-micro micro_bench.cpp)
  target_link_libraries(forcelink-micro PRIVATE forcelink_master forcelink_slave benchmark::benchmark forcelink_warnings)
else()
  message(STATUS "forcelink-micro: Google Benchmark not found; the micro-benchmarks are not built")
endif()

# The Falcon driver's exchange against the simulated Falcon (tests/falcon_sim) and its baseline.
add_executable(forcelink-bench-falcon falcon_exchange.cpp)
target_link_libraries(forcelink-bench-falcon PRIVATE forcelink_falcon_sim forcelink_falcon nlohmann_json::nlohmann_json forcelink_warnings)
target_include_directories(forcelink-bench-falcon PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# One tick's DAQ exchange against the simulated board (tests/comedi_sim) and its baselines.
add_executable(forcelink-bench-daq daq_exchange.cpp)
target_link_libraries(forcelink-bench-daq PRIVATE forcelink_comedi_sim forcelink_daq PkgConfig::COMEDI nlohmann_json::nlohmann_json
                      forcelink_warnings)
target_include_directories(forcelink-bench-daq PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# Compiled alone in the unity build: a file-scope `using namespace protocol;` would reach the files after it.
set_source_files_properties(forcelink_cases.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
