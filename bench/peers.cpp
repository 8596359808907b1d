// The peers whose library was not found at configure time: a "skipped" entry saying so, not a figure.
#include "peers.hpp"

namespace forcelink::bench {

#ifndef FORCELINK_HAVE_ZEROMQ
json zeromq_ping_pong(std::size_t, std::size_t, double) {
  return {{"skipped", "ZeroMQ (libzmq3-dev) was not found when forcelink was configured"}};
}
#endif

#ifndef FORCELINK_HAVE_OPENIGTLINK
json openigtlink_ping_pong(double) {
  return {{"skipped", "OpenIGTLink (libopenigtlink-dev) was not found when forcelink was configured"}};
}
#endif

}  // namespace forcelink::bench
