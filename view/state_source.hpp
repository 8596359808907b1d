#pragma once
// What a view shows, from either side of the link: an observer's copy of the slave's feedback
// (forcelink-view, on any machine), or the master's own ticks (forcelink-master --view: the operator's
// screen, which also has the handle, the engagement and the link's round trip). The view server reads a
// source on its own thread.
#include <cstdint>

#include "common/net/slave_watcher.hpp"
#include "common/trial/live_rows.hpp"
#include "protocol/messages.hpp"

namespace forcelink::view {

struct ViewState {
  protocol::EnvFeedback slave;  ///< the slave's newest feedback (as the master last acted on it)
  bool slave_connected = false;
  std::uint64_t updates = 0;  ///< how many states the source has had (a view's "anything new?")
  bool has_master = false;    ///< the master's own view: `master` is its newest tick
  TrialRow master;
};

/// The recording's engagement column (0, 1, 2) by name.
inline const char* engagement_name(std::uint8_t e) {
  return e == 2 ? "enabled" : e == 1 ? "aligning" : "disabled";
}

class StateSource {
 public:
  virtual ~StateSource() = default;
  [[nodiscard]] virtual protocol::Welcome welcome() const = 0;
  [[nodiscard]] virtual std::uint64_t updates() const = 0;
  /// The newest state; from the view server's thread only.
  [[nodiscard]] virtual ViewState latest() = 0;
  /// Which side this is, for the page's title and the Foxglove server's name.
  [[nodiscard]] virtual const char* side() const = 0;
};

/// The slave, watched by an observer session.
class WatcherSource : public StateSource {
 public:
  explicit WatcherSource(const SlaveWatcher& watcher) : watcher_(watcher) {}
  [[nodiscard]] protocol::Welcome welcome() const override { return watcher_.welcome(); }
  [[nodiscard]] std::uint64_t updates() const override { return watcher_.updates(); }
  [[nodiscard]] ViewState latest() override {
    ViewState s;
    s.slave = watcher_.latest();
    s.slave_connected = watcher_.connected();
    s.updates = watcher_.updates();
    return s;
  }
  [[nodiscard]] const char* side() const override { return "observer"; }

 private:
  const SlaveWatcher& watcher_;
};

/// The master's ticks, as its loop pushed them (the slave's part is the feedback that tick acted on).
class MasterSource : public StateSource {
 public:
  MasterSource(LiveRows& rows, protocol::Welcome welcome) : rows_(rows), welcome_(std::move(welcome)) {}
  [[nodiscard]] protocol::Welcome welcome() const override { return welcome_; }
  [[nodiscard]] std::uint64_t updates() const override { return rows_.rows(); }
  [[nodiscard]] ViewState latest() override {
    ViewState s;
    s.updates = rows_.rows();
    s.has_master = true;
    s.master = rows_.latest();
    const TrialRow& r = s.master;
    s.slave.env_force_n = r.env_force_n;
    s.slave.slave_position_m = r.slave_position_m;
    s.slave.slave_velocity_mps = r.slave_velocity_mps;
    s.slave.in_contact = r.contact != 0;
    s.slave.depth_m = r.depth_m;
    s.slave.contact_obstacle =
        r.contact_obstacle < 0 ? protocol::kNoObstacle : static_cast<std::uint16_t>(r.contact_obstacle);
    s.slave.contact_point_m = r.contact_point_m;
    s.slave_connected = r.link_ok != 0;
    return s;
  }
  [[nodiscard]] const char* side() const override { return "master"; }

 private:
  LiveRows& rows_;
  protocol::Welcome welcome_;
};

}  // namespace forcelink::view
