#include "view/igtl.hpp"

#include <bit>
#include <cstring>

namespace forcelink::view::igtl {

namespace {
void put_u16(std::string& out, std::uint16_t v) {
  out.push_back(static_cast<char>(v >> 8));
  out.push_back(static_cast<char>(v & 0xFF));
}
void put_u32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((v >> shift) & 0xFF));
}
void put_u64(std::string& out, std::uint64_t v) {
  for (int shift = 56; shift >= 0; shift -= 8) out.push_back(static_cast<char>((v >> shift) & 0xFF));
}
void put_field(std::string& out, std::string_view text, std::size_t width) {
  const std::size_t n = std::min(text.size(), width);
  out.append(text.substr(0, n));
  out.append(width - n, '\0');
}
void put_f32(std::string& out, double v) {
  put_u32(out, std::bit_cast<std::uint32_t>(static_cast<float>(v)));
}

constexpr std::uint64_t kPolynomial = 0x42F0E1EBA9EA3693ULL;
constexpr std::array<std::uint64_t, 256> make_table() {
  std::array<std::uint64_t, 256> t{};
  for (std::uint64_t i = 0; i < 256; ++i) {
    std::uint64_t c = i << 56;
    for (int b = 0; b < 8; ++b) c = (c & (1ULL << 63)) ? (c << 1) ^ kPolynomial : c << 1;
    t[i] = c;
  }
  return t;
}
constexpr std::array<std::uint64_t, 256> kTable = make_table();
}  // namespace

std::uint64_t crc64(std::string_view bytes) noexcept {
  std::uint64_t crc = 0;
  for (unsigned char c : bytes) crc = kTable[((crc >> 56) ^ c) & 0xFF] ^ (crc << 8);
  return crc;
}

std::string header(std::string_view type, std::string_view device, std::uint64_t unix_ns,
                   std::string_view body) {
  std::string out;
  out.reserve(kHeaderBytes);
  put_u16(out, 1);
  put_field(out, type, 12);
  put_field(out, device, 20);
  const std::uint64_t seconds = unix_ns / 1'000'000'000, rest = unix_ns % 1'000'000'000;
  const std::uint64_t fraction = (rest << 32) / 1'000'000'000;
  put_u64(out, (seconds << 32) | fraction);
  put_u64(out, body.size());
  put_u64(out, crc64(body));
  return out;
}

std::string transform(std::string_view device, std::uint64_t unix_ns,
                      const std::array<std::array<double, 3>, 3>& R,
                      const std::array<double, 3>& translation_mm) {
  std::string body;
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) put_f32(body, R[row][col]);
  for (double v : translation_mm) put_f32(body, v);
  return header("TRANSFORM", device, unix_ns, body) + body;
}

std::string string(std::string_view device, std::uint64_t unix_ns, std::string_view text) {
  std::string body;
  const std::size_t n = std::min<std::size_t>(text.size(), 65535);
  put_u16(body, 3);  // US-ASCII
  put_u16(body, static_cast<std::uint16_t>(n));
  body.append(text.substr(0, n));
  return header("STRING", device, unix_ns, body) + body;
}

}  // namespace forcelink::view::igtl
