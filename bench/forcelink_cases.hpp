#pragma once
// forcelink's own figures, each measured the way its baseline is.
#include <functional>

#include "bench_util.hpp"

namespace forcelink::bench {

/// ForceDemand → slave step → EnvFeedback in lockstep over loopback TCP (the slave in this process).
json forcelink_round_trip(double seconds);
/// The scripted operator against the scalpel/skin slave in lockstep: over loopback TCP and in process.
json replay_throughput(double seconds);

/// A real-time trial's demand round trip (sent → its feedback received) over loopback at 1 kHz, with the
/// master's loop phase-locked to the slave's or free running, and how the lock did.
json realtime_round_trip(double seconds, bool phase_lock, int priority = 0);
/// The lockstep round trip over TLS 1.3 (certificates from scripts/certs in source_dir) against the same in
/// the clear, alternating in rounds; and the time to connect (TCP, TLS, Hello, Welcome) each way.
json tls_round_trip(double seconds, const std::string& source_dir);
/// The master's and the slave's 1 kHz loops during a real-time trial over loopback, with `baseline` (the bare
/// loop) run on a thread of its own at the same time.
json loop_timing(double seconds, const std::function<json()>& baseline, int priority = 0);
/// N lockstep sessions on one slave at once.
json scale_sessions(int sessions, double seconds);
/// A real-time controller's round trip with `observers` observers attached.
json scale_observers(int observers, double seconds);
/// The slave loop's lateness with `views` forcelink-views open, against none in the same run.
/// The slave loop with `browsers` views open (docs/PERFORMANCE.md §10).
struct ViewLoad {
  LatencyHistogram lateness;      ///< the slave loop's, against its absolute deadlines
  double messages_per_s = 0;      ///< states each view received a second
  bool priority_applied = false;  ///< the slave's loop got the SCHED_FIFO priority asked for
};
ViewLoad view_load(int browsers, double seconds, int priority = 0);
/// Peak RSS and file descriptors of forcelink-slave and forcelink-master processes in a real-time session.
json footprint(const std::string& build_dir, const std::string& master_config, double seconds);

}  // namespace forcelink::bench
