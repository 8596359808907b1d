#pragma once
// Programs that reach the simulated Falcons must run under umockdev's preload library: in their own
// process (the driver's tests, the Falcon bench: rerun_under_umockdev) or as a child of the test bed
// (forcelink-falcon-sim: add_umockdev_preload before exec).
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace forcelink::falcon_sim {

/// Puts umockdev's preload library first in LD_PRELOAD for this process's next exec.
inline void add_umockdev_preload() {
  std::string preload = "libumockdev-preload.so.0";
  if (const char* more = std::getenv("LD_PRELOAD")) preload.append(":").append(more);
  ::setenv("LD_PRELOAD", preload.c_str(), 1);
  std::string asan = "verify_asan_link_order=0";  // the preload comes before ASan's runtime: allow it
  if (const char* more = std::getenv("ASAN_OPTIONS")) asan.append(":").append(more);
  ::setenv("ASAN_OPTIONS", asan.c_str(), 1);
}

/// Re-runs this program under the preload library unless it already runs under it.
inline void rerun_under_umockdev(char** argv) {
  const char* loaded = std::getenv("LD_PRELOAD");
  if (loaded && std::strstr(loaded, "libumockdev-preload")) return;
  add_umockdev_preload();
  ::execv("/proc/self/exe", argv);
  std::perror("re-running under umockdev's preload library");
  std::exit(1);
}

}  // namespace forcelink::falcon_sim
