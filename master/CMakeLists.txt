add_library(forcelink_master
  analog_arm_device.cpp
  crossover.cpp
  manipulator3_device.cpp
  reach_operator.cpp
  arm_device.cpp
  devices.cpp
  falcon/falcon_device.cpp
  falcon/falcon_firmware.cpp
  falcon/falcon_kinematics.cpp
  falcon/falcon_packet.cpp
  falcon/falcon_pipeline.cpp
  falcon/ftdi_link.cpp
  mapping.cpp
  operator_population.cpp
  control_stages.cpp
  master_controller.cpp
  phase_lock.cpp
  realtime_client.cpp
  realtime_trial.cpp
  recorded_trajectory.cpp
  recorder.cpp
  scripted_operator.cpp
  startup_check.cpp
  stop_signals.cpp
  tcp_lockstep_link.cpp
  trial.cpp)
target_link_libraries(forcelink_master PUBLIC forcelink_common PRIVATE PkgConfig::LIBUSB forcelink_warnings)

add_executable(forcelink-master main.cpp)
target_link_libraries(forcelink-master PRIVATE forcelink_master CLI11::CLI11 forcelink_warnings)
target_link_libraries(forcelink-master PRIVATE forcelink_view)
# forcelink-falcon: a Falcon on the bench: list, firmware, home, show, LEDs, a gentle spring or wall.
add_executable(forcelink-falcon falcon/falcon_tool.cpp)
target_link_libraries(forcelink-falcon PRIVATE forcelink_master CLI11::CLI11 forcelink_warnings)
