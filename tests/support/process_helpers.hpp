#pragma once
// Paths and files for the tests that run forcelink's programs as real processes.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/temp_files.hpp"

namespace forcelink::testing {

/// True in the sanitizer trees, where a process's RSS says nothing of its own growth (ASan keeps freed
/// memory in quarantine; TSan shadows every byte).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

/// A program of the build tree: every test program lives in its tests/ folder, so the tree is the folder
/// above this program's own (a path found at run time, not compiled in, keeps the tests' objects the same in
/// every checkout, which the compiler cache needs).
inline std::string binary(const std::string& relative) {
  static const std::string tree =
      std::filesystem::read_symlink("/proc/self/exe").parent_path().parent_path().string();
  return tree + "/" + relative;
}

/// `argv` run at SCHED_FIFO (priority 10) where this process may (root or CAP_SYS_NICE, as CI has), else as it
/// is. For a simulated device and the daemon it runs: real hardware keeps its timing on its own processor
/// whatever the host does, and its stand-in must not lose it to a loaded host's other work (beside a busy
/// loop per core, a normal-priority Falcon exchange took 2.2 ms at the median against the 2 ms tick).
inline bool device_priority_permitted() {
  static const bool permitted = std::system("/usr/bin/chrt -f 10 /bin/true >/dev/null 2>&1") == 0;
  return permitted;
}
inline std::vector<std::string> at_device_priority(std::vector<std::string> argv) {
  if (device_priority_permitted()) argv.insert(argv.begin(), {"/usr/bin/chrt", "-f", "10"});
  return argv;
}

/// `argv` run ahead of the host's normal work (nice -10) where this process may, never at SCHED_FIFO. For a
/// simulated device in lockstep: it runs as fast as it can, so at SCHED_FIFO it would hold both cores (the
/// Falcon's twin and its master took 205 % of two) until the kernel throttles every real-time task for the
/// rest of its second, and another test's real-time daemons with them (a watchdog trip, 110 missed
/// deadlines at once); yet the driver's loss timeout is wall time, so beside busy loops it must not starve.
inline std::vector<std::string> ahead_of_normal_work(std::vector<std::string> argv) {
  if (device_priority_permitted()) argv.insert(argv.begin(), {"/usr/bin/nice", "-n", "-10"});
  return argv;
}

/// Waits (polling, at most `limit`) until a process's log says `text`; whether it did.
template <class Process>
bool wait_for_log(const Process& process, const std::string& text, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (process.log().find(text) == std::string::npos && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return process.log().find(text) != std::string::npos;
}

/// Writes text to a new temporary file and returns its path.
inline std::string temp_text(const std::string& name, const std::string& text) {
  const std::string path = temp_file(name);
  std::ofstream(path) << text;
  return path;
}

/// [s] CPU time (user + system) a process has used so far, from /proc/PID/stat.
inline double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream rest(stat.substr(stat.rfind(')') + 2));
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

}  // namespace forcelink::testing
