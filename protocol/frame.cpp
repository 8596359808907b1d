#include "protocol/frame.hpp"

#include <algorithm>
#include <cstring>

#include "protocol/crc32c.hpp"
#include "protocol/wire_io.hpp"

namespace forcelink::protocol {
namespace {
constexpr std::size_t kCrcOffset = 24;  // the CRC covers bytes [0, 24) of the header, then the payload

std::uint32_t frame_crc(std::span<const std::uint8_t> frame, std::size_t payload_length) noexcept {
  const std::uint32_t c = crc32c(frame.first(kCrcOffset));
  return crc32c(frame.subspan(kHeaderSize, payload_length), c);
}
}  // namespace

std::size_t seal_frame(FrameHeader h, std::span<std::uint8_t> frame) noexcept {
  WireWriter w(frame.first(kHeaderSize));
  for (auto b : kMagic) w.u8(b);
  w.u8(h.version.major);
  w.u8(h.version.minor);
  w.u8(h.type);
  w.u8(h.flags);
  w.u32(h.sequence);
  w.u64(h.timestamp_ns);
  w.u32(h.payload_length);
  const std::uint32_t crc = frame_crc(frame, h.payload_length);
  w.u32(crc);
  return kHeaderSize + h.payload_length;
}

// Room for the header and a typical message; a larger payload grows the buffer only after its length has
// been checked against kMaxPayload, so a hostile length never allocates.
FrameDecoder::FrameDecoder() : buffer_(kHeaderSize + 256) {}

void FrameDecoder::next() noexcept {
  if (status_ == Status::kError) return;
  filled_ = 0;
  have_header_ = false;
  status_ = Status::kNeedMore;
}

std::size_t FrameDecoder::feed(std::span<const std::uint8_t> bytes) noexcept {
  std::size_t used = 0;
  while (status_ == Status::kNeedMore && used < bytes.size()) {
    const std::size_t want = (have_header_ ? kHeaderSize + header_.payload_length : kHeaderSize) - filled_;
    const std::size_t take = std::min(want, bytes.size() - used);
    std::memcpy(buffer_.data() + filled_, bytes.data() + used, take);
    filled_ += take;
    used += take;
    // Magic is checked as soon as its bytes arrive, so garbage is refused without waiting for a header.
    const auto magic_seen = static_cast<std::ptrdiff_t>(std::min(filled_, kMagic.size()));
    if (!have_header_ && !std::equal(buffer_.begin(), buffer_.begin() + magic_seen, kMagic.begin())) {
      fail(ProtocolError::kBadMagic);
      break;
    }
    if (take < want) break;
    if (!have_header_) {
      parse_header();
      if (status_ == Status::kError) break;
      if (header_.payload_length > 0) continue;
    }
    if (frame_crc(buffer_, header_.payload_length) != header_.crc) {
      fail(ProtocolError::kBadCrc);
      break;
    }
    status_ = Status::kFrameReady;
  }
  return used;
}

void FrameDecoder::parse_header() noexcept {
  WireReader r(std::span<const std::uint8_t>(buffer_).first(kHeaderSize));
  for (std::size_t i = 0; i < kMagic.size(); ++i) r.u8();
  header_.version.major = r.u8();
  header_.version.minor = r.u8();
  header_.type = r.u8();
  header_.flags = r.u8();
  header_.sequence = r.u32();
  header_.timestamp_ns = r.u64();
  header_.payload_length = r.u32();
  header_.crc = r.u32();
  have_header_ = true;
  // The length is checked before a single payload byte is stored: an absurd length costs nothing.
  if (header_.version.major != kVersionMajor) return fail(ProtocolError::kIncompatibleMajor);
  if (header_.payload_length > kMaxPayload) return fail(ProtocolError::kPayloadTooLarge);
  if (kHeaderSize + header_.payload_length > buffer_.size())
    buffer_.resize(kHeaderSize + header_.payload_length);
}

}  // namespace forcelink::protocol
