#pragma once
// Explicit little-endian field encoding. Every field is written byte by byte, so the wire format does not
// depend on the host's endianness, padding or struct layout (no struct is ever memcpy'd onto the wire).
#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>

namespace forcelink::protocol {

/// Writes fields into a caller-owned buffer. Overflow is sticky: ok() turns false and nothing more is
/// written.
class WireWriter {
 public:
  explicit WireWriter(std::span<std::uint8_t> out) : out_(out) {}

  void u8(std::uint8_t v) { put(v, 1); }
  void u16(std::uint16_t v) { put(v, 2); }
  void u32(std::uint32_t v) { put(v, 4); }
  void u64(std::uint64_t v) { put(v, 8); }
  void f64(double v) { put(std::bit_cast<std::uint64_t>(v), 8); }
  /// A u16 byte count followed by the UTF-8 bytes.
  void text(std::string_view s) {
    u16(static_cast<std::uint16_t>(s.size()));
    if (!reserve(s.size())) return;
    std::memcpy(out_.data() + pos_, s.data(), s.size());
    pos_ += s.size();
  }

  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] std::size_t size() const { return pos_; }

 private:
  bool reserve(std::size_t n) {
    if (!ok_ || out_.size() - pos_ < n) ok_ = false;
    return ok_;
  }
  void put(std::uint64_t v, std::size_t n) {
    if (!reserve(n)) return;
    for (std::size_t i = 0; i < n; ++i) out_[pos_ + i] = static_cast<std::uint8_t>(v >> (8 * i));
    pos_ += n;
  }

  std::span<std::uint8_t> out_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

/// Reads fields from a byte span. Underflow is sticky: ok() turns false and every later read yields zero.
class WireReader {
 public:
  explicit WireReader(std::span<const std::uint8_t> in) : in_(in) {}

  std::uint8_t u8() { return static_cast<std::uint8_t>(get(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(get(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(get(4)); }
  std::uint64_t u64() { return get(8); }
  double f64() { return std::bit_cast<double>(get(8)); }
  std::string text() {
    const std::size_t n = u16();
    if (!ok_ || in_.size() - pos_ < n) {
      ok_ = false;
      return {};
    }
    std::string s(reinterpret_cast<const char*>(in_.data() + pos_), n);
    pos_ += n;
    return s;
  }

  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] std::size_t remaining() const { return in_.size() - pos_; }

 private:
  std::uint64_t get(std::size_t n) {
    if (!ok_ || in_.size() - pos_ < n) {
      ok_ = false;
      return 0;
    }
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v |= std::uint64_t{in_[pos_ + i]} << (8 * i);
    pos_ += n;
    return v;
  }

  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace forcelink::protocol
