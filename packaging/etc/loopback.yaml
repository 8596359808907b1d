# forcelink-slave@loopback: the scalpel against skin on this machine only (127.0.0.1:7700, no TLS needed),
# to try the unit:  systemctl start forcelink-slave@loopback
# then from this machine:  forcelink-master --config /usr/share/forcelink/configs/master-scalpel.yaml
# A lab's own slave: forcelink-certs lab ... writes /etc/forcelink/lab.yaml (docs/INSTALL.md). The examples
# are in /usr/share/forcelink/configs; `forcelink-slave --print-config` shows every key.
listen: "127.0.0.1:7700"
rate_hz: 1000            # [Hz] real-time loop
watchdog_ms: 25          # [ms] controller silence that zeroes the demand
max_demand: 9.0          # [N] largest |F_s| accepted
realtime_priority: 0     # SCHED_FIFO priority of the loop (the unit allows up to 95; 0: normal scheduling)
environment:
  model: scalpel_skin
