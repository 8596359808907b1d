#include "daq/last_resort_zero.hpp"

#include <comedi.h>
#include <sys/ioctl.h>

#include <time.h>

#include <atomic>
#include <cerrno>
#include <csignal>

namespace forcelink::daq {

namespace {
// SIGXCPU: a SCHED_FIFO loop past RLIMIT_RTTIME; SIGTRAP, SIGSYS (seccomp): each dumps core by default too.
constexpr int kFatalSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGXCPU, SIGTRAP, SIGSYS};

enum SlotState : int { kFree, kFilling, kArmed };

/// One board's precomputed list, in static storage: the handler reads it, nothing is allocated.
struct Slot {
  std::atomic<int> state{kFree};
  int fd = -1;
  unsigned n = 0;
  comedi_insn insns[kMaxZeroWrites]{};
  lsampl_t data[kMaxZeroWrites]{};
};
Slot g_slots[kMaxArmedBoards];
struct sigaction g_previous[sizeof kFatalSignals / sizeof kFatalSignals[0]];
std::atomic<bool> g_installed{false};
std::atomic<bool> g_dying{false};
std::atomic<int> g_writes_in_flight{0};

/// Waits, in 100 µs sleeps, until no write is in flight or 20 ms have passed (a write the signal interrupted
/// on this very thread never finishes).
void wait_for_writes_in_flight() noexcept {
  const timespec pause{0, 100'000};
  for (int i = 0; i < 200 && g_writes_in_flight.load() > 0; ++i) nanosleep(&pause, nullptr);
}

static_assert(std::atomic<int>::is_always_lock_free, "the handler reads the slots' state without a lock");

extern "C" void on_fatal_signal(int sig) {
  const int saved_errno = errno;
  g_dying.store(true);
  wait_for_writes_in_flight();
  send_last_resort_zeros();
  // The process dies as it would have: the previous action (the default, or a sanitizer's report) once
  // this handler returns and the raised signal is delivered (or the faulting instruction runs again).
  for (std::size_t i = 0; i < std::size(kFatalSignals); ++i)
    if (kFatalSignals[i] == sig) sigaction(sig, &g_previous[i], nullptr);
  raise(sig);
  errno = saved_errno;
}

void install_handlers() {
  bool expected = false;
  if (!g_installed.compare_exchange_strong(expected, true)) return;
  struct sigaction action {};
  action.sa_handler = on_fatal_signal;
  sigfillset(&action.sa_mask);  // no other signal's handler runs on top of this one
  for (std::size_t i = 0; i < std::size(kFatalSignals); ++i)
    sigaction(kFatalSignals[i], &action, &g_previous[i]);
}
}  // namespace

int arm_last_resort_zero(int fd, std::span<const ZeroWrite> writes, int slot) noexcept {
  if (fd < 0 || writes.size() > kMaxZeroWrites) return -1;
  if (slot < 0) {
    for (std::size_t i = 0; i < kMaxArmedBoards && slot < 0; ++i) {
      int expected = kFree;
      if (g_slots[i].state.compare_exchange_strong(expected, kFilling)) slot = static_cast<int>(i);
    }
    if (slot < 0) return -1;
  } else {
    g_slots[slot].state.store(kFilling);  // the handler skips it while it changes
  }
  Slot& s = g_slots[slot];
  s.fd = fd;
  s.n = static_cast<unsigned>(writes.size());
  for (std::size_t i = 0; i < writes.size(); ++i) {
    s.data[i] = writes[i].value;
    s.insns[i] = {INSN_WRITE, 1, &s.data[i], writes[i].subdevice, writes[i].chanspec, {0, 0, 0}};
  }
  s.state.store(kArmed);
  install_handlers();
  return slot;
}

void disarm_last_resort_zero(int slot) noexcept {
  if (slot >= 0 && static_cast<std::size_t>(slot) < kMaxArmedBoards) g_slots[slot].state.store(kFree);
}

int send_last_resort_zeros() noexcept {
  int sent = 0;
  for (Slot& s : g_slots) {
    if (s.state.load() != kArmed || s.n == 0) continue;
    comedi_insnlist list{s.n, s.insns};
    if (ioctl(s.fd, COMEDI_INSNLIST, &list) == static_cast<int>(s.n)) ++sent;
  }
  return sent;
}

bool dying() noexcept {
  return g_dying.load();
}

WriteInFlight::WriteInFlight() noexcept {
  g_writes_in_flight.fetch_add(1);
}

WriteInFlight::~WriteInFlight() {
  g_writes_in_flight.fetch_sub(1);
}

}  // namespace forcelink::daq
