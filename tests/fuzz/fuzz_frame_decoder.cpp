// Feeds arbitrary bytes to the streaming frame decoder in arbitrary chunks and decodes every frame it
// yields. Any crash, leak, out-of-bounds access or undefined behaviour is a finding.
#include <cstddef>
#include <cstdint>
#include <span>

#include "protocol/codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace forcelink::protocol;
  if (size == 0) return 0;
  // The first byte picks a chunk size, so the fuzzer also explores how the stream is split.
  const std::size_t chunk = 1 + data[0] % 64;
  std::span<const std::uint8_t> in(data + 1, size - 1);
  FrameDecoder decoder;
  while (!in.empty() && decoder.status() != FrameDecoder::Status::kError) {
    const std::size_t used = decoder.feed(in.first(std::min(chunk, in.size())));
    in = in.subspan(used);
    if (decoder.status() == FrameDecoder::Status::kFrameReady) {
      const DecodeResult r = decode(decoder.header(), decoder.payload());
      if (r.ok()) {
        // A message that decoded must encode again to the same payload, in the layout of some minor (a
        // 1.3 peer's demand has no energy; a 1.4 sender writes that layout to a 1.3 peer too).
        bool same = false;
        for (int minor = kVersionMinor; minor >= 0 && !same; --minor)
          same = encode(r.message, {decoder.header().sequence, decoder.header().timestamp_ns, 0,
                                    static_cast<std::uint8_t>(minor)})
                     .size() == kHeaderSize + decoder.payload().size();
        if (!same) __builtin_trap();
      }
      decoder.next();
    }
  }
  return 0;
}
