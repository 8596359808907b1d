// Decodes arbitrary payloads as every message type (past the CRC, which the frame fuzzer rarely gets by):
// byte 0 picks the type, byte 1 the flags, the rest is the payload. Any crash or undefined behaviour is a
// bug.
#include <cstddef>
#include <cstdint>
#include <span>

#include "protocol/codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace forcelink::protocol;
  if (size < 2) return 0;
  FrameHeader h;
  h.type = static_cast<std::uint8_t>(data[0] % 9);  // 0 and 8 are unknown types
  h.flags = data[1];
  const std::span<const std::uint8_t> payload(data + 2, size - 2);
  h.payload_length = static_cast<std::uint32_t>(payload.size());
  const DecodeResult r = decode(h, payload);
  if (r.ok()) {
    // Whatever decodes must encode again, to a frame that decodes to the same message.
    const auto again = encode(r.message, {});
    FrameDecoder d;
    d.feed(again);
    if (d.status() != FrameDecoder::Status::kFrameReady) __builtin_trap();
    const DecodeResult back = decode(d.header(), d.payload());
    if (!back.ok() || !(back.message == r.message)) __builtin_trap();
  }
  return 0;
}
