# The +-10 V boards through comedilib (docs/DEVICES.md): a library of its own, linked only by the programs
# that drive a board (forcelink-daq here; forcelink-master and forcelink-slave through their analog arm's
# library), so that comedilib reaches no other program (docs/ARCHITECTURE.md, "Rooms").
add_library(forcelink_daq analog_joint.cpp comedi_board.cpp last_resort_zero.cpp range_choice.cpp)
target_link_libraries(forcelink_daq PUBLIC forcelink_common PRIVATE PkgConfig::COMEDI forcelink_warnings)

# forcelink-daq: list, watch and calibrate a DAQ board's inputs (docs/DEVICES.md).
add_executable(forcelink-daq main.cpp)
target_link_libraries(forcelink-daq PRIVATE forcelink_daq CLI11::CLI11 forcelink_warnings)
