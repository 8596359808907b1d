add_library(forcelink_link link_proxy.cpp)
target_link_libraries(forcelink_link PUBLIC forcelink_common PRIVATE forcelink_warnings)

add_executable(forcelink-link main.cpp)
target_link_libraries(forcelink-link PRIVATE forcelink_link CLI11::CLI11 forcelink_warnings)
