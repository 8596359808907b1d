#pragma once
// A trial in real time: the master controller on a FixedRateLoop, against the RealtimeClient's mailboxes.
// The watchdog lives here: feedback older than watchdog_ms (or none at all) means link_ok = false, and the
// controller renders zero force on that very tick.
#include "master/realtime_client.hpp"
#include "master/trial.hpp"

namespace forcelink::master {

TrialSummary run_realtime(RealtimeClient& client, MasterController& controller, const Device& device,
                          const TrialOptions& options, double rate_hz, double watchdog_ms, int priority = 0);

}  // namespace forcelink::master
