#pragma once
// Why hardware can no longer be used — a master's device, a slave's hardware environment — as a value: the
// kind, which code acts on, and the words, which people read. Read on the real-time path (no allocation):
// the words belong to the faulted object, which outlives whoever reads them, and never change once set.
#include <cstdint>

namespace forcelink {

enum class FaultKind : std::uint8_t {
  kNone,
  kLost,         ///< "device lost": it stopped answering, or its bus failed (unplugged; a USB or board error)
  kImplausible,  ///< "device fault": it answers with what it cannot read (an input at the end of its range, a
                 ///< rate no arm reaches: a broken wire)
};

/// The words a fault's message begins with ("device lost: …").
constexpr const char* to_string(FaultKind k) noexcept {
  switch (k) {
    case FaultKind::kNone:
      return "no fault";
    case FaultKind::kLost:
      return "device lost";
    case FaultKind::kImplausible:
      return "device fault";
  }
  return "device fault";
}

struct Fault {
  FaultKind kind = FaultKind::kNone;
  const char* text = "";  ///< the whole message, "device lost: …" (empty when kNone)

  [[nodiscard]] explicit constexpr operator bool() const noexcept { return kind != FaultKind::kNone; }
};

}  // namespace forcelink
