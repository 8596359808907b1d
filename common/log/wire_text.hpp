#pragma once
// Text that came from the wire (a client's name, a Bye's or a Reject's reason) made safe to write into a log
// line or to send to another peer: a peer cannot forge a log line, hide text from a terminal, or make a
// strict reader of our frames see invalid UTF-8.
#include <cstddef>
#include <string>
#include <string_view>

namespace forcelink {

/// [bytes] The longest name or reason kept from the wire, before escaping.
inline constexpr std::size_t kMaxWireTextBytes = 64;

/// `raw` as valid UTF-8 with no control character: C0 controls and DEL are written as `\xNN`, the backslash
/// as `\\`, the C1 controls, the bidirectional overrides and isolates (U+202A–U+202E, U+2066–U+2069) and the
/// line and paragraph separators (U+2028, U+2029) as `\u{NNNN}`; each byte of an invalid sequence becomes
/// U+FFFD. Only the first `max_bytes` bytes of `raw` are read (a character the cap cuts is dropped); when
/// there were more, "…" (U+2026) ends the result. The result is at most 4 × max_bytes + 3 bytes long (4: a
/// byte's `\xNN`, or 8 for the 2 or 3 bytes of a `\u{NNNN}`).
[[nodiscard]] std::string sanitize_wire_text(std::string_view raw, std::size_t max_bytes = kMaxWireTextBytes);

}  // namespace forcelink
