#pragma once
// How a connection stamps its frames: the header's sequence is +1 for each frame on the wire, whichever
// thread writes it (the io thread, or the direct writer while the io thread writes nothing), and the payload
// is in the layout of the minor the session negotiated.
#include <cstdint>
#include <span>

#include "common/rt/clock.hpp"
#include "protocol/codec.hpp"

namespace forcelink {

struct FrameEncoder {
  std::uint32_t next_sequence = 0;
  std::uint8_t peer_minor = protocol::kVersionMinor;

  /// Call it only when the frame goes to the socket: the sequence counts frames on the wire. 0: the message
  /// does not fit (a field over its maximum).
  std::size_t encode(const protocol::Message& m, std::span<std::uint8_t> out) noexcept {
    const std::size_t n = protocol::encode(m, {next_sequence, monotonic_ns(), 0, peer_minor}, out);
    if (n > 0) ++next_sequence;  // a frame that was never sent takes no number
    return n;
  }
};

}  // namespace forcelink
