include(GoogleTest)

# One test program per area; every test is registered with ctest by name.
# forcelink_test(NAME [SERIAL] SOURCES...): SERIAL runs each of its tests alone (ctest's RUN_SERIAL).
function(forcelink_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "SERIAL" "" "")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE forcelink_warnings GTest::gtest_main)
  set(serial "")
  if(arg_SERIAL)
    set(serial RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES ${serial} ENVIRONMENT
                       "FORCELINK_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

forcelink_test(protocol_tests protocol/codec_test.cpp protocol/crc32c_test.cpp protocol/decoder_test.cpp
               protocol/version_test.cpp protocol/conformance_test.cpp)
target_link_libraries(protocol_tests PRIVATE forcelink_protocol)

forcelink_test(common_tests common/config_test.cpp common/latest_value_test.cpp common/histogram_test.cpp
               common/one_way_delay_test.cpp common/disturbance_observer_test.cpp
               common/manipulator3_kinematics_test.cpp common/manipulator3_test.cpp
               common/reach_plan_test.cpp common/delay_line_test.cpp common/passivity_test.cpp
               common/log_throttle_test.cpp common/wire_text_test.cpp net/admission_test.cpp)
target_link_libraries(common_tests PRIVATE forcelink_common)
target_include_directories(common_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

forcelink_test(slave_tests slave/scalpel_skin_test.cpp slave/arm1dof_test.cpp slave/server_test.cpp
               slave/bad_input_test.cpp slave/contact_crossing_test.cpp slave/welcome_parameters_test.cpp
               slave/manipulator3_env_test.cpp slave/realtime_engine_test.cpp)
target_link_libraries(slave_tests PRIVATE forcelink_slave)
target_include_directories(slave_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

forcelink_test(master_tests master/crossover_test.cpp master/operator_noise_test.cpp master/normal_deviates_test.cpp master/mapping_test.cpp master/control_stages_test.cpp master/operator_population_test.cpp
               master/phase_lock_test.cpp falcon/kinematics_test.cpp falcon/packet_test.cpp
               falcon/firmware_test.cpp)
target_link_libraries(master_tests PRIVATE forcelink_master forcelink_falcon)
target_include_directories(master_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

forcelink_test(integration_tests integration/closed_loop_test.cpp integration/split_equals_whole_test.cpp
               integration/manipulator3_trial_test.cpp
               integration/golden_recording_test.cpp integration/registry_test.cpp integration/delay_test.cpp
               integration/device_lifecycle_test.cpp
               integration/phase_lock_loop_test.cpp integration/engagement_wire_test.cpp
               integration/realtime_elapsed_test.cpp)
target_link_libraries(integration_tests PRIVATE forcelink_master forcelink_slave forcelink_analysis)
target_include_directories(integration_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# A kind registered from test code alone, through the slave, the master, the view, Foxglove and the analysis.
forcelink_test(kind_tests integration/new_kind_test.cpp)
target_link_libraries(kind_tests PRIVATE forcelink_master forcelink_slave forcelink_analysis forcelink_view)
target_include_directories(kind_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

forcelink_test(tls_tests net/tls_test.cpp net/tls_handover_test.cpp)
target_link_libraries(tls_tests PRIVATE forcelink_master forcelink_slave)
target_include_directories(tls_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

forcelink_test(deadband_tests codec/perceptual_deadband_test.cpp codec/lost_sample_test.cpp
               integration/deadband_wire_test.cpp
               integration/deadband_study_test.cpp integration/deadband_slave_stream_test.cpp
               integration/deadband_master_receiver_test.cpp)
target_link_libraries(deadband_tests PRIVATE forcelink_master forcelink_slave forcelink_analysis)
target_include_directories(deadband_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

forcelink_test(deadband_process_tests integration/deadband_process_test.cpp integration/tdpa_count_process_test.cpp)
target_link_libraries(deadband_process_tests PRIVATE forcelink_analysis)
target_include_directories(deadband_process_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(deadband_process_tests forcelink-master forcelink-slave)

forcelink_test(process_tests integration/process_test.cpp integration/config_error_test.cpp)
target_link_libraries(process_tests PRIVATE forcelink_analysis)
target_include_directories(process_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(process_tests forcelink-master forcelink-slave forcelink-analyze forcelink-view)

# The slave's port against a hostile peer (issue 35): real daemons, real sockets.
forcelink_test(hostile_peer_tests integration/hostile_peer_test.cpp)
target_link_libraries(hostile_peer_tests PRIVATE forcelink_common)
target_include_directories(hostile_peer_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(hostile_peer_tests forcelink-master forcelink-slave)

forcelink_test(link_health_tests integration/link_health_test.cpp)
target_link_libraries(link_health_tests PRIVATE forcelink_analysis)
target_include_directories(link_health_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(link_health_tests forcelink-master forcelink-slave)

forcelink_test(analysis_tests analysis/metrics_test.cpp analysis/coupling_metrics_test.cpp analysis/reach_metrics_test.cpp analysis/recording_test.cpp analysis/study_test.cpp
               analysis/twoport_test.cpp)
target_link_libraries(analysis_tests PRIVATE forcelink_analysis)
target_include_directories(analysis_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(analysis_tests forcelink-slave)

# The plotting scripts on a real recording, a two-port sweep and a study: each must write its PNG files.
add_test(NAME Scripts.PlotsARecordingATwoPortAndAStudy
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/plots_smoke_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})

# Master and slave as two hosts: two network namespaces and a veth pair (root; skipped, saying so, without).
# One test a case, each in namespaces of its own (named by its pid), so they may run beside the others.
foreach(case Across Outage LongOutage Throttled Tls)
  string(REGEX REPLACE "([a-z])([A-Z])" "\\1-\\2" arg "${case}")
  string(TOLOWER "${arg}" arg)
  add_test(NAME Scripts.TwoHosts.${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/two_hosts_test.sh ${PROJECT_BINARY_DIR} ${arg})
  set_tests_properties(Scripts.TwoHosts.${case} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# Its own program: it replaces the global allocator to count allocations on the loop threads.
forcelink_test(no_allocation_tests common/no_allocation_test.cpp)
target_link_libraries(no_allocation_tests PRIVATE forcelink_master forcelink_slave)
# GCC 12 pairs the replaced operators with their inlined callers and warns falsely: both sides are ours.
target_compile_options(no_allocation_tests PRIVATE -Wno-mismatched-new-delete)

# A smoke run of the benchmark harness: it must produce valid JSON with every figure and its ratio. Not a
# measurement — no timing is asserted here (benchmarks are not tests).
if(FORCELINK_BENCH)
  add_test(NAME Bench.QuickRunProducesEveryFigure
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/bench_smoke_test.sh ${PROJECT_BINARY_DIR})
endif()

# The simulated Falcon below libusb (umockdev), its program for whole-path runs, and the driver's tests
# against it. The tests re-run themselves under umockdev's preload library. The simulation is written from
# the device's public description: it links nothing of the driver (forcelink_falcon), only the hand's
# interface (master/devices/device.hpp, a header) and common types.
pkg_check_modules(UMOCKDEV REQUIRED IMPORTED_TARGET umockdev-1.0 gobject-2.0)
add_library(forcelink_falcon_sim falcon_sim/simulated_falcon.cpp falcon_sim/usb_testbed.cpp
            falcon_sim/ftdi_chip.cpp falcon_sim/novint_packet.cpp falcon_sim/delta_linkage.cpp
            falcon_sim/motors_encoders.cpp)
target_link_libraries(forcelink_falcon_sim PUBLIC forcelink_common PkgConfig::UMOCKDEV PRIVATE forcelink_warnings)

forcelink_test(falcon_twin_tests falcon_sim/twin_test.cpp)
target_link_libraries(falcon_twin_tests PRIVATE forcelink_falcon_sim)
target_include_directories(falcon_twin_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(falcon_usb_tests falcon/usb_test.cpp falcon/pipeline_test.cpp falcon/tool_test.cpp
               falcon/behaviour_test.cpp)
target_link_libraries(falcon_usb_tests PRIVATE forcelink_falcon_sim forcelink_falcon forcelink_warnings GTest::gtest)
target_include_directories(falcon_usb_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
gtest_discover_tests(falcon_usb_tests DISCOVERY_TIMEOUT 30)
add_dependencies(falcon_usb_tests forcelink-falcon)
# It runs the driver's config against the twin, so it lives with the driver's tests.
add_executable(forcelink-falcon-sim falcon/sim_main.cpp)
target_link_libraries(forcelink-falcon-sim PRIVATE forcelink_falcon_sim forcelink_master CLI11::CLI11 forcelink_warnings)

# The whole path with the simulated Falcon, as processes (forcelink-falcon-sim runs forcelink-master).
forcelink_test(falcon_process_tests falcon/end_to_end_test.cpp)
target_link_libraries(falcon_process_tests PRIVATE forcelink_common nlohmann_json::nlohmann_json)
target_include_directories(falcon_process_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(falcon_process_tests forcelink-falcon-sim forcelink-master forcelink-slave forcelink-analyze)

# Simulated DAQ boards below comedilib (umockdev) and the DAQ layer's tests against them.
add_library(forcelink_comedi_sim comedi_sim/simulated_board.cpp)
target_link_libraries(forcelink_comedi_sim PUBLIC forcelink_common PkgConfig::UMOCKDEV PRIVATE PkgConfig::COMEDI forcelink_warnings)
add_executable(daq_tests daq/comedi_board_test.cpp daq/analog_arm_test.cpp daq/analog_arm_env_test.cpp daq/analog_split_test.cpp
  daq/analog_loop_timing_test.cpp daq/board_profiles_test.cpp daq/broken_wire_test.cpp)
target_link_libraries(daq_tests PRIVATE forcelink_comedi_sim forcelink_master_analog_arm forcelink_slave_analog_arm
                      forcelink_warnings GTest::gtest)
target_include_directories(daq_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(forcelink-comedi-sim comedi_sim/main.cpp)
target_link_libraries(forcelink-comedi-sim PRIVATE forcelink_comedi_sim forcelink_master forcelink_slave CLI11::CLI11
                      forcelink_warnings)
# Seed 001's prototype as processes (forcelink-comedi-sim runs each daemon against its board).
forcelink_test(daq_process_tests daq/analog_process_test.cpp daq/analog_signals_test.cpp daq/analog_crash_test.cpp)
target_link_libraries(daq_process_tests PRIVATE forcelink_analysis)
target_include_directories(daq_process_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(daq_process_tests forcelink-comedi-sim forcelink-master forcelink-slave forcelink-daq)
gtest_discover_tests(daq_tests DISCOVERY_TIMEOUT 30 PROPERTIES ENVIRONMENT "FORCELINK_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# forcelink-view: its server against bad input (in process), and the page in headless chromium (processes).
forcelink_test(view_tests view/view_server_test.cpp view/scene_test.cpp)
target_link_libraries(view_tests PRIVATE forcelink_view forcelink_slave)
target_include_directories(view_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# forcelink-link's proxy: delay, jitter, bandwidth, holds and resets with real sockets and a real slave.
forcelink_test(link_tests link/link_proxy_test.cpp)
target_link_libraries(link_tests PRIVATE forcelink_link forcelink_master forcelink_slave)
target_include_directories(link_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# The OpenIGTLink bridge against libopenigtlink's own parser and client (skipped, saying so, without it).
forcelink_test(igtl_tests view/igtl_test.cpp)
target_link_libraries(igtl_tests PRIVATE forcelink_view forcelink_slave)
target_include_directories(igtl_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
find_package(OpenIGTLink QUIET PATHS /usr/lib/openigtlink)
if(OpenIGTLink_FOUND)
  target_link_libraries(igtl_tests PRIVATE ${OpenIGTLink_LIBRARIES})
  target_include_directories(igtl_tests SYSTEM PRIVATE ${OpenIGTLink_INCLUDE_DIRS})
  target_link_directories(igtl_tests PRIVATE ${OpenIGTLink_LIBRARY_DIRS})
  target_compile_definitions(igtl_tests PRIVATE FORCELINK_HAVE_OPENIGTLINK)
endif()
# Software WebGL takes both cores for a while: these run alone (RUN_SERIAL), so neither the browser's update
# rate nor the other tests' timing suffers.
forcelink_test(view_process_tests SERIAL view/view_process_test.cpp)
target_link_libraries(view_process_tests PRIVATE forcelink_common)
target_include_directories(view_process_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(view_process_tests forcelink-view forcelink-master forcelink-slave)
# The view's servers and the master's view under floods (issue 35): real processes, sockets from the test.
# RUN_SERIAL: one of them counts the master's missed deadlines against the same trial without the flood.
forcelink_test(view_flood_tests SERIAL view/view_flood_test.cpp)
target_link_libraries(view_flood_tests PRIVATE forcelink_common)
target_include_directories(view_flood_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(view_flood_tests forcelink-view forcelink-master forcelink-slave)

# Numbers in the docs come from runs: every marked table of study, delay and operator figures in docs/*.md is
# what forcelink-study prints now (scripts/docs-figures --check names each block that differs). The plain
# tree only: its optimised build is the one the figures were made with.
# Two tests so they run side by side: about 3 s and 8 s of CPU on this machine, but minutes of wall time
# beside a loaded build (180 s was seen at a load of 14), hence their own timeout.
if(NOT FORCELINK_SANITIZE)
  add_test(NAME Docs.TheOperatorStudysFiguresMatchWhatItsProgramPrints
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/docs-figures --check --only operator-study
                   --build ${PROJECT_BINARY_DIR})
  add_test(NAME Docs.TheDelayFiguresMatchWhatTheirProgramsPrint
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/docs-figures --check
                   --only delay-scalpel,delay-arms,delay-one-operator --build ${PROJECT_BINARY_DIR})
  # docs/DATA_REDUCTION.md's deadband sweep and floors (issue 37): about 16 s of CPU.
  add_test(NAME Docs.TheDeadbandFiguresMatchWhatTheirProgramPrints
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/docs-figures --check --only deadband-sweep,deadband-floors
                   --build ${PROJECT_BINARY_DIR})
  set_tests_properties(Docs.TheOperatorStudysFiguresMatchWhatItsProgramPrints
                       Docs.TheDelayFiguresMatchWhatTheirProgramsPrint
                       Docs.TheDeadbandFiguresMatchWhatTheirProgramPrints PROPERTIES TIMEOUT 900)
endif()

# House style's "small functions": no function in the project's C++ over 80 lines (scripts/check-function-length).
add_test(NAME Style.NoFunctionOver80Lines
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-function-length --repo ${PROJECT_SOURCE_DIR} --max 80)

# The real-time loops know nothing of the network: nothing under an rt/ folder reaches Asio or common/net/
# (scripts/check-rt-includes), and the check itself refuses a loop's file that does, directly or through a
# header of its own.
add_test(NAME Style.RealtimeLoopsIncludeNoNetwork
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-rt-includes --repo ${PROJECT_SOURCE_DIR})
add_test(NAME Style.TheRealtimeIncludeCheckRefusesALoopThatReachesTheNetwork
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/rt_includes_check_test.sh ${PROJECT_SOURCE_DIR})

# The Debian package from cpack to purge (docs/INSTALL.md): root and dpkg (CI; skipped, saying so, without).
# RUN_SERIAL: it installs onto this machine, and its loopback trials want their ticks.
# The plain tree only: a package is built from it, never from a sanitizer's.
if(NOT FORCELINK_SANITIZE)
  add_test(NAME Package.BuildsInstallsRunsAndPurgesTheDeb
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/package_test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(Package.BuildsInstallsRunsAndPurgesTheDeb PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()
# Every shipped systemd unit passes systemd-analyze verify (the programs it names staged as installed).
add_test(NAME Package.SystemdUnitsVerify
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts/units_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(Package.SystemdUnitsVerify PROPERTIES SKIP_RETURN_CODE 77)

# Compiled alone in the unity build: a file-scope `using namespace protocol;` would reach the files after it.
set_source_files_properties(slave/bad_input_test.cpp slave/server_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
