add_library(forcelink_view view_server.cpp foxglove.cpp igtl.cpp igtl_bridge.cpp scene_json.cpp peer_limits.cpp
            page_files.cpp)
target_link_libraries(forcelink_view PUBLIC forcelink_common PRIVATE nlohmann_json::nlohmann_json forcelink_warnings)

add_executable(forcelink-view main.cpp)
target_link_libraries(forcelink-view PRIVATE forcelink_view forcelink_slave forcelink_service_notify CLI11::CLI11
                      forcelink_warnings)
