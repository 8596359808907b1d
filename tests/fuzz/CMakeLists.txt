# libFuzzer targets (clang only): ./scripts/fuzz builds them in build-fuzz/ and runs each with its corpus.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Boost 1.74 REQUIRED)
set(FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_compile_options(forcelink_protocol PRIVATE -fsanitize=fuzzer-no-link,address,undefined)

function(forcelink_fuzz name)
  add_executable(fuzz_${name} fuzz_${name}.cpp ${ARGN})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
  target_link_libraries(fuzz_${name} PRIVATE forcelink_protocol Eigen3::Eigen yaml-cpp Boost::headers)
  target_compile_options(fuzz_${name} PRIVATE ${FUZZ_FLAGS})
  target_link_options(fuzz_${name} PRIVATE ${FUZZ_FLAGS})
endfunction()

forcelink_fuzz(frame_decoder)
forcelink_fuzz(message_decode)
# The config loader with the kind registries it consults (their rows name the environments' and devices'
# factories, so those link in too, though the fuzzer only loads).
set(FORCELINK_KINDS
    ${PROJECT_SOURCE_DIR}/slave/environments.cpp ${PROJECT_SOURCE_DIR}/slave/scalpel_skin.cpp
    ${PROJECT_SOURCE_DIR}/slave/arm1dof.cpp ${PROJECT_SOURCE_DIR}/slave/analog_arm.cpp
    ${PROJECT_SOURCE_DIR}/slave/manipulator3.cpp ${PROJECT_SOURCE_DIR}/slave/hardware_environment.cpp
    ${PROJECT_SOURCE_DIR}/slave/rt/hardware_lease.cpp
    ${PROJECT_SOURCE_DIR}/master/devices.cpp ${PROJECT_SOURCE_DIR}/master/manipulator3_device.cpp
    ${PROJECT_SOURCE_DIR}/master/reach_operator.cpp
    ${PROJECT_SOURCE_DIR}/master/scripted_operator.cpp ${PROJECT_SOURCE_DIR}/master/crossover.cpp
    ${PROJECT_SOURCE_DIR}/master/recorded_trajectory.cpp
    ${PROJECT_SOURCE_DIR}/master/arm_device.cpp ${PROJECT_SOURCE_DIR}/master/mapping.cpp
    ${PROJECT_SOURCE_DIR}/common/model/task.cpp ${PROJECT_SOURCE_DIR}/common/model/reach_plan.cpp
    ${PROJECT_SOURCE_DIR}/common/model/environment_kinds.cpp
    ${PROJECT_SOURCE_DIR}/master/falcon/falcon_device.cpp ${PROJECT_SOURCE_DIR}/master/falcon/falcon_pipeline.cpp
    ${PROJECT_SOURCE_DIR}/master/falcon/falcon_firmware.cpp ${PROJECT_SOURCE_DIR}/master/falcon/falcon_kinematics.cpp
    ${PROJECT_SOURCE_DIR}/master/falcon/falcon_packet.cpp ${PROJECT_SOURCE_DIR}/master/falcon/ftdi_link.cpp
    ${PROJECT_SOURCE_DIR}/common/rt/latency_histogram.cpp ${PROJECT_SOURCE_DIR}/master/analog_arm_device.cpp
    ${PROJECT_SOURCE_DIR}/common/daq/comedi_board.cpp ${PROJECT_SOURCE_DIR}/common/daq/range_choice.cpp
    ${PROJECT_SOURCE_DIR}/common/daq/last_resort_zero.cpp
    ${PROJECT_SOURCE_DIR}/common/daq/analog_joint.cpp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(COMEDI REQUIRED IMPORTED_TARGET comedilib)
forcelink_fuzz(config_loader ${PROJECT_SOURCE_DIR}/common/config/loader.cpp ${PROJECT_SOURCE_DIR}/common/config/schema.cpp
               ${PROJECT_SOURCE_DIR}/common/config/printer.cpp ${PROJECT_SOURCE_DIR}/common/net/endpoint.cpp
               ${FORCELINK_KINDS})
find_package(spdlog REQUIRED)  # the Falcon device logs
target_link_libraries(fuzz_config_loader PRIVATE PkgConfig::LIBUSB PkgConfig::COMEDI spdlog::spdlog)
forcelink_fuzz(recording ${PROJECT_SOURCE_DIR}/analysis/recording.cpp ${PROJECT_SOURCE_DIR}/common/trial/trial_row.cpp)
