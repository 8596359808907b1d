add_library(forcelink_slave
  analog_arm.cpp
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
  in_process_link.cpp)
target_link_libraries(forcelink_slave PUBLIC forcelink_common PRIVATE forcelink_warnings)

add_executable(forcelink-slave main.cpp)
target_link_libraries(forcelink-slave PRIVATE forcelink_slave CLI11::CLI11 forcelink_warnings)
