add_library(forcelink_common
  app/cli.cpp
  app/source_dir.cpp
  app/startup_check.cpp
  ${PROJECT_BINARY_DIR}/generated/common/app/source_dir.cpp
  config/host_port.cpp
  config/loader.cpp
  config/printer.cpp
  config/schema.cpp
  log/log_throttle.cpp
  log/wire_text.cpp
  model/environment_kinds.cpp
  model/task.cpp
  model/reach_plan.cpp
  net/admission.cpp
  net/direct_writer.cpp
  net/endpoint.cpp
  net/frame_connection.cpp
  net/frame_socket.cpp
  net/handshake.cpp
  net/loop_wakeup.cpp
  net/slave_watcher.cpp
  net/tls.cpp
  net/tls_socket_bio.cpp
  rt/fixed_rate_loop.cpp
  rt/latency_histogram.cpp
  trial/trial_row.cpp)
target_include_directories(forcelink_common PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
# Boost.Asio 1.74's awaitable.hpp uses std::exchange without <utility>; include it first everywhere.
target_compile_options(forcelink_common PUBLIC -include utility)
target_link_libraries(forcelink_common
  PUBLIC forcelink_protocol Eigen3::Eigen yaml-cpp Boost::headers spdlog::spdlog Threads::Threads OpenSSL::SSL
  PRIVATE forcelink_warnings)

# sd_notify, for the daemons that tell their systemd unit they are ready (the slave, the view): a library
# of its own, so that the master, which tells nothing, does not load libsystemd and what it pulls in
# (libgcrypt, libgpg-error, liblz4, liblzma, libzstd, libcap: 0.8 MB of the master's peak RSS, issue 36).
add_library(forcelink_service_notify app/service_notify.cpp)
target_link_libraries(forcelink_service_notify PUBLIC forcelink_common PRIVATE PkgConfig::SYSTEMD forcelink_warnings)

# Compiled alone in the unity build: a file-scope `using namespace protocol;` would reach the files after it.
set_source_files_properties(net/handshake.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
