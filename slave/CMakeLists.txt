add_library(forcelink_slave
  arm1dof.cpp
  hardware_environment.cpp
  manipulator3.cpp
  realtime_feedback.cpp
  rt/hardware_lease.cpp
  rt/realtime_engine.cpp
  scalpel_skin.cpp
  server.cpp
  session.cpp
  environments.cpp
  slave_config.cpp
  slave_core.cpp
  startup.cpp
  in_process_link.cpp)
target_link_libraries(forcelink_slave PUBLIC forcelink_common PRIVATE forcelink_warnings)

# Seed 001's real 1-DOF slave arm on a +-10 V board (environment.model: analog_arm): a library of its own,
# linked only by the programs that drive it, so that comedilib reaches no other (docs/ARCHITECTURE.md).
add_library(forcelink_slave_analog_arm analog/analog_arm.cpp analog/analog_arm_kind.cpp)
target_link_libraries(forcelink_slave_analog_arm PUBLIC forcelink_slave forcelink_daq PRIVATE forcelink_warnings)

add_executable(forcelink-slave main.cpp)
target_link_libraries(forcelink-slave PRIVATE forcelink_slave forcelink_slave_analog_arm forcelink_service_notify
                      CLI11::CLI11 forcelink_warnings)

# Compiled alone in the unity build: a file-scope `using namespace protocol;` would reach the files after it.
set_source_files_properties(session.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
