add_library(forcelink_common
  cli.cpp
  config_loader.cpp
  config_printer.cpp
  config_schema.cpp
  endpoint.cpp
  fixed_rate_loop.cpp
  frame_connection.cpp
  frame_socket.cpp
  handshake.cpp
  latency_histogram.cpp
  loop_wakeup.cpp
  task.cpp
  trial_row.cpp)
target_include_directories(forcelink_common PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
# Boost.Asio 1.74's awaitable.hpp uses std::exchange without <utility>; include it first everywhere.
target_compile_options(forcelink_common PUBLIC -include utility)
target_link_libraries(forcelink_common
  PUBLIC forcelink_protocol Eigen3::Eigen yaml-cpp Boost::headers spdlog::spdlog Threads::Threads
  PRIVATE forcelink_warnings)
