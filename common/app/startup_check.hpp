#pragma once
// --check (forcelink-slave and forcelink-master; a unit's ExecStartPre): everything about a config that can
// be known without starting — the file itself, the certificates, the device nodes and this user's rights on
// them, the real-time limits — each found problem named, then what would run. Exit 0 when it would start,
// 2 when it would not (docs/INSTALL.md).
#include <functional>
#include <string>
#include <vector>

#include "common/net/tls.hpp"

namespace forcelink::app {

class CheckReport {
 public:
  /// Runs `check`; what it returns is a passed line, what it throws (any exception) a problem under `what`.
  void check(const std::string& what, const std::function<std::string()>& check);
  void passed(const std::string& line) { lines_.push_back({Kind::kPassed, line}); }
  /// It would start, but not as the config asks (SCHED_FIFO refused: it would run at normal priority).
  void warning(const std::string& line) { lines_.push_back({Kind::kWarning, line}); }
  void problem(const std::string& line) { lines_.push_back({Kind::kProblem, line}); }
  void would_run(const std::string& line) { would_run_ = line; }
  [[nodiscard]] bool failed() const;
  /// Prints one line a finding, then what would run (or that nothing would); returns the exit code (0, 2).
  int print(const std::string& program) const;

 private:
  enum class Kind { kPassed, kWarning, kProblem };
  struct Line {
    Kind kind;
    std::string text;
  };
  std::vector<Line> lines_;
  std::string would_run_;
};

/// The certificate, its key and the CA (readable, PEM, the key private and matching): the context the
/// daemon would build, built and dropped. Nothing when TLS is off.
void check_tls(CheckReport& report, const TlsSettings& settings, TlsSide side);

/// Every device node the effective config names (a value under /dev/, found in its YAML, whatever the kind):
/// a character device this user may read and write. Not opened: a running daemon may hold it.
void check_device_nodes(CheckReport& report, const std::string& effective_yaml);

/// Whether this process may take SCHED_FIFO at `priority` (RLIMIT_RTPRIO, or CAP_SYS_NICE); 0 asks nothing.
void check_realtime_priority(CheckReport& report, int priority, const std::string& key);

}  // namespace forcelink::app
