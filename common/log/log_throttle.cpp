#include "common/log/log_throttle.hpp"

namespace forcelink {

namespace {
bool ended(std::uint64_t start_ns, std::uint64_t now_ns) {
  return now_ns - start_ns >= LogThrottle::kWindowNs;
}
}  // namespace

LogThrottle::Verdict LogThrottle::allow(std::string_view peer, std::string_view kind, std::uint64_t now_ns) {
  Verdict verdict;
  Window& w = window_of(peer, kind, now_ns, verdict.summary);
  if (w.written < limits_.lines_per_key && total_allows(now_ns)) {
    ++w.written;
    verdict.write = true;
  } else {
    ++w.suppressed;
  }
  return verdict;
}

LogThrottle::Window& LogThrottle::window_of(std::string_view peer, std::string_view kind, std::uint64_t now_ns,
                                            std::optional<Summary>& ended_summary) {
  Key key{std::string(peer), std::string(kind)};
  auto it = keys_.find(key);
  if (it == keys_.end() && keys_.size() >= limits_.max_keys) {
    // The table is full: this peer's lines are told with all the others' beyond it.
    key.first = std::string(kOtherPeers);
    it = keys_.find(key);
  }
  if (it == keys_.end()) return keys_.emplace(std::move(key), Window{now_ns, 0, 0}).first->second;
  Window& w = it->second;
  if (ended(w.start_ns, now_ns)) {
    if (w.suppressed > 0) ended_summary = Summary{it->first.first, it->first.second, w.suppressed};
    w = Window{now_ns, 0, 0};
  }
  return w;
}

bool LogThrottle::total_allows(std::uint64_t now_ns) {
  if (ended(total_.start_ns, now_ns) || total_.written == 0) total_ = Window{now_ns, 0, 0};
  if (total_.written >= limits_.lines_total) return false;
  ++total_.written;
  return true;
}

std::vector<LogThrottle::Summary> LogThrottle::take_due(std::uint64_t now_ns) {
  std::vector<Summary> due;
  for (auto it = keys_.begin(); it != keys_.end();) {
    if (!ended(it->second.start_ns, now_ns)) {
      ++it;
      continue;
    }
    if (it->second.suppressed > 0) due.push_back({it->first.first, it->first.second, it->second.suppressed});
    it = keys_.erase(it);  // a quiet key is forgotten: the table holds only this second's peers
  }
  if (due.size() > limits_.lines_total && limits_.lines_total > 0) {
    // Many peers at once: the first ones by name, the rest as one line.
    Summary rest{std::string(kOtherPeers), "any", 0};
    for (std::size_t i = limits_.lines_total - 1; i < due.size(); ++i) rest.suppressed += due[i].suppressed;
    due.resize(limits_.lines_total - 1);
    due.push_back(std::move(rest));
  }
  return due;
}

std::optional<std::uint64_t> LogThrottle::next_due_ns() const {
  std::optional<std::uint64_t> next;
  for (const auto& [key, w] : keys_)
    if (w.suppressed > 0 && (!next || w.start_ns + kWindowNs < *next)) next = w.start_ns + kWindowNs;
  return next;
}

std::string LogThrottle::text(const Summary& s) {
  return std::to_string(s.suppressed) + " more '" + s.kind + "' from " + s.peer + " in the last second";
}

}  // namespace forcelink
