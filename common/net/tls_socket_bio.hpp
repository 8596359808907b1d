#pragma once
// OpenSSL on a TCP descriptor without SIGPIPE and with a per-call choice of waiting (the master's blocking
// frame socket, common/net/frame_socket.hpp). OpenSSL's own socket BIO writes with write(2): a peer gone
// raises SIGPIPE, which the frame socket used to hold blocked around each write, three system calls per
// frame (docs/LATENCY.md, "TLS"). This one sends with MSG_NOSIGNAL, and reads with MSG_DONTWAIT when asked.
#include <openssl/bio.h>

namespace forcelink {

/// How the BIO's reads wait: kBlock (the descriptor's own SO_RCVTIMEO bounds it) or kNoWait.
enum class TlsRead { kBlock, kNoWait };

/// A BIO over `fd` (not closed with it), whose reads wait as `*read_mode` says when they are made. The caller
/// keeps read_mode alive as long as the BIO. nullptr when OpenSSL cannot make one.
BIO* make_tls_socket_bio(int fd, const TlsRead* read_mode);

}  // namespace forcelink
