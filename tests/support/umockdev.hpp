#pragma once
// What the simulated devices below their libraries (the Falcon below libusb, DAQ boards below comedilib)
// share about umockdev: running a program under its preload library, a device node whose ioctls a handler
// answers on umockdev's worker thread, and reading the client's memory behind an ioctl's pointers.
#include <signal.h>
#include <sys/wait.h>
#include <umockdev.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace forcelink::testing {

/// Puts umockdev's preload library first in LD_PRELOAD for this process's next exec.
inline void add_umockdev_preload() {
  std::string preload = "libumockdev-preload.so.0";
  if (const char* more = std::getenv("LD_PRELOAD")) preload.append(":").append(more);
  ::setenv("LD_PRELOAD", preload.c_str(), 1);
  std::string asan = "verify_asan_link_order=0";  // the preload comes before ASan's runtime: allow it
  if (const char* more = std::getenv("ASAN_OPTIONS")) asan.append(":").append(more);
  ::setenv("ASAN_OPTIONS", asan.c_str(), 1);
}

/// Re-runs this program under the preload library unless it already runs under it (programs that reach
/// simulated devices in their own process: the tests, the Falcon bench).
inline void rerun_under_umockdev(char** argv) {
  const char* loaded = std::getenv("LD_PRELOAD");
  if (loaded && std::strstr(loaded, "libumockdev-preload")) return;
  add_umockdev_preload();
  ::execv("/proc/self/exe", argv);
  std::perror("re-running under umockdev's preload library");
  std::exit(1);
}

/// What an ioctl handler's callbacks work on, on umockdev's worker thread, and share with the test's thread.
struct HandlerState {
  std::mutex mutex;       ///< held by every callback, and by the test around what it shares with them
  bool detached = false;  ///< the owner has let go: callbacks answer without reaching the test's objects
};

/// A UMockdevIoctlBase whose signals call back with the `State` (a HandlerState) they share with its owner.
/// umockdev's test bed neither joins its worker thread nor waits for the worker to drop its references to a
/// handler (its listener's, its clients'): a callback (an ioctl, or a client's close seen late) can run while
/// the owner is destroyed, or after. So each connection holds a reference on the state, and the destructor
/// first waits out a callback in progress (the state's mutex) and marks the state detached, then disconnects:
/// after it returns no callback reaches what the test destroys next (a plant, a hand).
template <class State>
class IoctlHandler {
 public:
  explicit IoctlHandler(std::shared_ptr<State> state)
      : state_(std::move(state)), handler_(umockdev_ioctl_base_new()) {}
  ~IoctlHandler() {
    {
      std::lock_guard lock(state_->mutex);
      state_->detached = true;
    }
    for (const gulong id : connections_) g_signal_handler_disconnect(handler_, id);
    g_object_unref(handler_);
  }
  IoctlHandler(const IoctlHandler&) = delete;
  IoctlHandler& operator=(const IoctlHandler&) = delete;

  /// Routes `signal` to `callback`, whose last argument (gpointer) is for state_of().
  void connect(const char* signal, GCallback callback) {
    connections_.push_back(g_signal_connect_data(handler_, signal, callback,
                                                 new std::shared_ptr<State>(state_), &IoctlHandler::release,
                                                 GConnectFlags{}));
  }
  /// The state behind a callback's last argument.
  static State& state_of(gpointer data) { return **static_cast<std::shared_ptr<State>*>(data); }

  [[nodiscard]] UMockdevIoctlBase* get() const { return handler_; }
  [[nodiscard]] State& state() const { return *state_; }

 private:
  static void release(gpointer data, GClosure*) { delete static_cast<std::shared_ptr<State>*>(data); }

  std::shared_ptr<State> state_;
  UMockdevIoctlBase* handler_;
  std::vector<gulong> connections_;
};

/// The test bed's directory (UMOCKDEV_DIR for a program run under it).
inline std::string root_of(UMockdevTestbed* tb) {
  char* root = umockdev_testbed_get_root_dir(tb);
  std::string out = root;
  g_free(root);
  return out;
}

/// Creates the device node `node` (/dev/...) in the test bed — the file umockdev's preload opens — and routes
/// its ioctls to `handler`. Returns the file's path (removing it unplugs the node). Throws naming `what`.
inline std::string attach_node(UMockdevTestbed* tb, const std::string& node, UMockdevIoctlBase* handler,
                               const std::string& what) {
  const std::string file = root_of(tb) + node;
  g_mkdir_with_parents(file.substr(0, file.rfind('/')).c_str(), 0755);
  g_file_set_contents(file.c_str(), "", 0, nullptr);
  GError* error = nullptr;
  if (!umockdev_testbed_attach_ioctl(tb, node.c_str(), handler, &error)) {
    const std::string why = error ? error->message : "?";
    g_clear_error(&error);
    throw std::runtime_error("umockdev could not attach the " + what + "'s ioctl handler: " + why);
  }
  return file;
}

/// `len` bytes of the client's memory at `offset` into `d` (a pointer there), or null when unreadable.
inline UMockdevIoctlData* resolve(UMockdevIoctlData* d, std::size_t offset, std::size_t len) {
  GError* error = nullptr;
  UMockdevIoctlData* out = umockdev_ioctl_data_resolve(d, offset, len, &error);
  g_clear_error(&error);
  return out;
}

/// A signal the simulation received (SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGTSTP, SIGCONT), to pass on to the
/// program it runs; and whether SIGUSR1 asked it to report.
inline std::atomic<int> pending_signal{0};
inline std::atomic<bool> report_asked{false};
extern "C" inline void note_signal(int s) {
  if (s == SIGUSR1)
    report_asked.store(true);
  else
    pending_signal.store(s);
}

/// Runs argv under umockdev's preload library in the test bed at `root`, passing on SIGINT, SIGTERM,
/// SIGHUP, SIGQUIT, SIGTSTP and SIGCONT (Ctrl-C reaches the program); SIGUSR1 calls `report` instead (what a
/// simulated device holds, mid-run). Returns its exit status (128 + the signal that ended it). `what` names
/// the simulation in errors; `started` learns the program's pid (for a test that kills it outright).
inline int run_under_testbed(const std::vector<std::string>& argv, const std::string& root,
                             const std::string& what, const std::function<void()>& report = nullptr,
                             const std::function<void(pid_t)>& started = nullptr) {
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGTSTP, SIGCONT, SIGUSR1}) std::signal(sig, note_signal);
  // A program killed mid-ioctl leaves umockdev's worker writing its answer to a closed socket: that must be
  // an error it handles, not the SIGPIPE that would end the simulation before it reports.
  std::signal(SIGPIPE, SIG_IGN);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(what + ": fork failed");
  if (pid == 0) {
    add_umockdev_preload();
    ::setenv("UMOCKDEV_DIR", root.c_str(), 1);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execvp(args[0], args.data());
    std::fprintf(stderr, "%s: cannot run %s: %s\n", what.c_str(), args[0], std::strerror(errno));
    ::_exit(127);
  }
  if (started) started(pid);
  for (;;) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid)
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (const int s = pending_signal.exchange(0)) ::kill(pid, s);
    if (report_asked.exchange(false) && report) report();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace forcelink::testing
