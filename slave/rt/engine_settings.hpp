#pragma once
// What the slave's real-time engine needs of the slave's config (SlaveConfig::engine_settings()), so that
// the loop's files include nothing of the config's network sections (listen address, TLS).
#include "slave/slave_core.hpp"

namespace forcelink::slave {

struct EngineSettings {
  double rate_hz = 1000.0;         ///< [Hz] the loop's rate, as the slave believes it keeps it
  double clock_skew_ppm = 0.0;     ///< [ppm] an emulated clock error: the loop ticks at rate_hz·(1 + skew)
  double watchdog_ms = 25.0;       ///< [ms] a demand older than this is zeroed
  double demand_window_us = 0.0;   ///< [µs] a demand this long before its tick is stepped at once (models)
  int realtime_priority = 0;       ///< SCHED_FIFO priority of the loop's thread (0: none)
  DemandRules demand;              ///< how a demand becomes the environment's input
};

}  // namespace forcelink::slave
