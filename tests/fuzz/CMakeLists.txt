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
# factories, so those link in too, though the fuzzer only loads). The hardware kinds' rows hold only their
# parameters (their code is a library of its own, docs/ARCHITECTURE.md): no driver, libusb or comedilib here.
set(FORCELINK_KINDS
    ${PROJECT_SOURCE_DIR}/slave/environments.cpp ${PROJECT_SOURCE_DIR}/slave/scalpel_skin.cpp
    ${PROJECT_SOURCE_DIR}/slave/arm1dof.cpp ${PROJECT_SOURCE_DIR}/slave/manipulator3.cpp
    ${PROJECT_SOURCE_DIR}/slave/hardware_environment.cpp ${PROJECT_SOURCE_DIR}/slave/rt/hardware_lease.cpp
    ${PROJECT_SOURCE_DIR}/master/devices/devices.cpp ${PROJECT_SOURCE_DIR}/master/devices/reach_task.cpp
    ${PROJECT_SOURCE_DIR}/master/devices/sim/manipulator3_device.cpp
    ${PROJECT_SOURCE_DIR}/master/operators/reach_operator.cpp
    ${PROJECT_SOURCE_DIR}/master/operators/scripted_operator.cpp ${PROJECT_SOURCE_DIR}/master/operators/crossover.cpp
    ${PROJECT_SOURCE_DIR}/master/operators/normal_deviates.cpp
    ${PROJECT_SOURCE_DIR}/master/operators/recorded_trajectory.cpp
    ${PROJECT_SOURCE_DIR}/master/devices/sim/arm_device.cpp ${PROJECT_SOURCE_DIR}/master/control/mapping.cpp
    ${PROJECT_SOURCE_DIR}/common/model/task.cpp ${PROJECT_SOURCE_DIR}/common/model/reach_plan.cpp
    ${PROJECT_SOURCE_DIR}/common/model/environment_kinds.cpp)
forcelink_fuzz(config_loader ${PROJECT_SOURCE_DIR}/common/config/loader.cpp ${PROJECT_SOURCE_DIR}/common/config/schema.cpp
               ${PROJECT_SOURCE_DIR}/common/config/printer.cpp ${PROJECT_SOURCE_DIR}/common/config/host_port.cpp
               ${FORCELINK_KINDS})
forcelink_fuzz(recording ${PROJECT_SOURCE_DIR}/analysis/recording.cpp ${PROJECT_SOURCE_DIR}/common/trial/trial_row.cpp)
