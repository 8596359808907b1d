add_library(forcelink_analysis metrics.cpp recording.cpp report.cpp slave_tip.cpp study.cpp twoport.cpp)
target_link_libraries(forcelink_analysis
  PUBLIC forcelink_common nlohmann_json::nlohmann_json
  PRIVATE forcelink_master forcelink_slave forcelink_warnings)

add_executable(forcelink-analyze analyze_main.cpp)
target_link_libraries(forcelink-analyze PRIVATE forcelink_analysis forcelink_slave CLI11::CLI11 forcelink_warnings)

add_executable(forcelink-study study_main.cpp)
target_link_libraries(forcelink-study PRIVATE forcelink_analysis CLI11::CLI11 forcelink_warnings)
add_dependencies(forcelink-study forcelink-slave)
