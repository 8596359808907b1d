# The master's rooms (docs/ARCHITECTURE.md, "Rooms"): control/, devices/ (with sim/), operators/, trial/ and
# link/ make forcelink_master, which no hardware library reaches. The hardware kinds are libraries of their
# own, linked only by the programs that drive them: forcelink_falcon (libusb) and forcelink_master_analog_arm
# (comedilib, through forcelink_daq).
add_library(forcelink_master
  control/control_stages.cpp
  control/mapping.cpp
  control/master_controller.cpp
  devices/devices.cpp
  devices/reach_task.cpp
  devices/sim/arm_device.cpp
  devices/sim/manipulator3_device.cpp
  link/realtime_client.cpp
  link/tcp_lockstep_link.cpp
  operators/crossover.cpp
  operators/normal_deviates.cpp
  operators/operator_population.cpp
  operators/reach_operator.cpp
  operators/recorded_trajectory.cpp
  operators/scripted_operator.cpp
  trial/phase_lock.cpp
  trial/realtime_trial.cpp
  trial/recorder.cpp
  trial/trial.cpp)
target_link_libraries(forcelink_master PUBLIC forcelink_common PRIVATE forcelink_warnings)

# The Novint Falcon's driver over libusb (device.kind: falcon; docs/DEVICES.md).
add_library(forcelink_falcon
  devices/falcon/falcon_device.cpp
  devices/falcon/falcon_firmware.cpp
  devices/falcon/falcon_kind.cpp
  devices/falcon/falcon_kinematics.cpp
  devices/falcon/falcon_packet.cpp
  devices/falcon/falcon_pipeline.cpp
  devices/falcon/ftdi_link.cpp)
target_link_libraries(forcelink_falcon PUBLIC forcelink_master PRIVATE PkgConfig::LIBUSB forcelink_warnings)

# Seed 001's 1-DOF master arm on a +-10 V board (device.kind: analog_arm).
add_library(forcelink_master_analog_arm devices/analog/analog_arm_device.cpp devices/analog/analog_arm_kind.cpp)
target_link_libraries(forcelink_master_analog_arm PUBLIC forcelink_master forcelink_daq PRIVATE forcelink_warnings)

# forcelink-master: the program (its main, its --check and its signal handling) with every device kind.
add_executable(forcelink-master main.cpp startup_check.cpp stop_signals.cpp)
target_link_libraries(forcelink-master PRIVATE forcelink_master forcelink_falcon forcelink_master_analog_arm
                      forcelink_view CLI11::CLI11 forcelink_warnings)
# forcelink-falcon: a Falcon on the bench: list, firmware, home, show, LEDs, a gentle spring or wall.
add_executable(forcelink-falcon devices/falcon/main.cpp)
target_link_libraries(forcelink-falcon PRIVATE forcelink_falcon CLI11::CLI11 forcelink_warnings)

# Compiled alone in the unity build: a file-scope `using namespace protocol;` would reach the files after it.
set_source_files_properties(link/realtime_client.cpp link/tcp_lockstep_link.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
