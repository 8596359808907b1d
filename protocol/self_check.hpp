#pragma once
#include <string>
#include <vector>

namespace forcelink::protocol {

struct SelfCheckLine {
  std::string what;
  bool passed = false;
};

/// A quick end-to-end check of this build's codec, run by `--self-check` and the demo: the CRC-32C check
/// value, a round trip of every message type through the streaming decoder one byte at a time, and the
/// refusal of a corrupted frame.
std::vector<SelfCheckLine> self_check();

}  // namespace forcelink::protocol
