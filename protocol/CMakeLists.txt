# The wire format only: no Asio, no threads, no clocks — pure encode/decode, so every byte is fuzzable.
add_library(forcelink_protocol
  codec.cpp
  crc32c.cpp
  frame.cpp
  protocol_error.cpp
  self_check.cpp
  version.cpp)
target_include_directories(forcelink_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(forcelink_protocol PRIVATE forcelink_warnings)
