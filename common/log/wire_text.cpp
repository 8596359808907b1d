#include "common/log/wire_text.hpp"

#include <cstdint>
#include <cstdio>

namespace forcelink {

namespace {

constexpr std::string_view kReplacement = "\xEF\xBF\xBD";  // U+FFFD
constexpr std::string_view kEllipsis = "\xE2\x80\xA6";     // U+2026

/// The length of the valid UTF-8 sequence at the start of `s` and its code point, or 0 when it is invalid
/// (overlong forms, surrogates and code points past U+10FFFF included, as RFC 3629 says).
std::size_t utf8_sequence(std::string_view s, char32_t& cp) {
  const auto b0 = static_cast<std::uint8_t>(s[0]);
  std::size_t n = 0;
  char32_t min = 0;
  if (b0 < 0x80) return cp = b0, 1;
  if ((b0 & 0xE0) == 0xC0) n = 2, cp = b0 & 0x1F, min = 0x80;
  else if ((b0 & 0xF0) == 0xE0) n = 3, cp = b0 & 0x0F, min = 0x800;
  else if ((b0 & 0xF8) == 0xF0) n = 4, cp = b0 & 0x07, min = 0x10000;
  else return 0;
  if (s.size() < n) return 0;
  for (std::size_t i = 1; i < n; ++i) {
    const auto b = static_cast<std::uint8_t>(s[i]);
    if ((b & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (b & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return n;
}

bool hidden_format_character(char32_t cp) {
  return (cp >= 0x202A && cp <= 0x202E) || (cp >= 0x2066 && cp <= 0x2069) || cp == 0x2028 || cp == 0x2029;
}

void append_escape(std::string& out, const char* format, unsigned value) {
  char buf[16];
  std::snprintf(buf, sizeof buf, format, value);
  out += buf;
}

}  // namespace

std::string sanitize_wire_text(std::string_view raw, std::size_t max_bytes) {
  const bool cut = raw.size() > max_bytes;
  std::string_view in = raw.substr(0, max_bytes);
  std::string out;
  out.reserve(in.size());
  while (!in.empty()) {
    char32_t cp = 0;
    const std::size_t n = utf8_sequence(in, cp);
    if (n == 0) {
      // A character that the cap cut in two is dropped whole: it was valid, only cut.
      if (cut && utf8_sequence(raw.substr(static_cast<std::size_t>(in.data() - raw.data())), cp) > in.size())
        break;
      out += kReplacement;
      in.remove_prefix(1);
      continue;
    }
    if (cp < 0x20 || cp == 0x7F)
      append_escape(out, "\\x%02X", static_cast<unsigned>(cp));
    else if (cp == '\\')
      out += "\\\\";
    else if ((cp >= 0x80 && cp < 0xA0) || hidden_format_character(cp))
      append_escape(out, "\\u{%04X}", static_cast<unsigned>(cp));
    else
      out.append(in.substr(0, n));
    in.remove_prefix(n);
  }
  if (cut) out += kEllipsis;
  return out;
}

}  // namespace forcelink
