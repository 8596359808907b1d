#pragma once
// The libraries a user would pick instead, on the same round trip with the same payload sizes. Both are
// optional: a peer whose library is missing answers {"skipped": why} (bench/peers.cpp).
#include "bench_util.hpp"

namespace forcelink::bench {

/// ZeroMQ PAIR sockets over tcp://127.0.0.1: `request` bytes there, `reply` bytes back.
json zeromq_ping_pong(std::size_t request, std::size_t reply, double seconds);

/// OpenIGTLink: a TRANSFORM message to an echo server and a TRANSFORM back (its fixed 106-byte frame).
json openigtlink_ping_pong(double seconds);

}  // namespace forcelink::bench
