#pragma once
// The last thing a dying process does for its boards (docs/DEVICES.md, "A crash"): on a fatal signal —
// SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT — no destructor runs, and a converter would hold the last torque
// with the amplifier enabled for as long as the board stays powered. So each board, once its channels are
// added, arms a *precomputed* instruction list that puts 0 V on its outputs and its digital lines low; the
// handler sends every armed list with one bare ioctl(COMEDI_INSNLIST) on the board's open descriptor —
// async-signal-safe: no allocation, no lock, no comedilib — then restores the signal's previous action (the
// default, or a sanitizer's) and raises it again, so the process still dies as it would have (a core dump).
// Before it sends them it stops every board's writes (a loop on another thread would otherwise put its next
// torque out after the zero, in the microseconds before the process is gone) and waits for one in flight.
// Not covered: SIGKILL (nothing runs: the heartbeat's watchdog is for that), a stack overflow on a thread
// without an alternate signal stack (the handler has no stack to run on), and a kernel that no longer
// answers.
#include <cstdint>
#include <span>

namespace forcelink::daq {

/// One instruction of a board's zero list: write `value` to `chanspec` on `subdevice`.
struct ZeroWrite {
  unsigned subdevice = 0, chanspec = 0;
  std::uint32_t value = 0;
};

/// At most this many boards, and writes per board, are armed at once.
inline constexpr std::size_t kMaxArmedBoards = 8, kMaxZeroWrites = 16;

/// Arms (or, with the same `slot`, re-arms) the zero list for the board open on `fd`; installs the handlers
/// on first use. Returns the slot, or −1 when every slot is taken or `writes` is too long (the board then has
/// no last-resort zero; the caller says so). Not for a signal handler.
int arm_last_resort_zero(int fd, std::span<const ZeroWrite> writes, int slot = -1) noexcept;
/// The board of `slot` is about to close: its list is no longer sent (its descriptor may be reused).
void disarm_last_resort_zero(int slot) noexcept;
/// Sends every armed list now, as the handler does (async-signal-safe); how many the kernel took whole.
int send_last_resort_zeros() noexcept;

/// A fatal signal's handler has begun: from then on no board writes anything but its zero, so that a loop on
/// another thread cannot put a torque back on after the last-resort zero and before the process dies.
[[nodiscard]] bool dying() noexcept;

/// Held around each board write: the handler waits (at most 20 ms) for writes in flight before it sends the
/// zeros, so that none lands after them.
class WriteInFlight {
 public:
  WriteInFlight() noexcept;
  ~WriteInFlight();
  WriteInFlight(const WriteInFlight&) = delete;
  WriteInFlight& operator=(const WriteInFlight&) = delete;
};

}  // namespace forcelink::daq
