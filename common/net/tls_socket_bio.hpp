#pragma once
// OpenSSL on a TCP descriptor without SIGPIPE and with a per-call choice of waiting (the master's blocking
// frame socket, common/net/frame_socket.hpp). OpenSSL's own socket BIO writes with write(2): a peer gone
// raises SIGPIPE, which the frame socket used to hold blocked around each write, three system calls per
// frame (docs/LATENCY.md, "TLS"). This one sends with MSG_NOSIGNAL, and reads with MSG_DONTWAIT when asked.
#include <openssl/bio.h>

namespace forcelink {

/// How the BIO's reads wait: kBlock (the descriptor's own SO_RCVTIMEO bounds each), kNoWait, or kBlockOnce:
/// the first read waits and the BIO then turns the mode to kNoWait. One SSL_read may make several reads to
/// complete a record; with kBlock each would wait a whole SO_RCVTIMEO, so a record that arrives in pieces
/// (or a peer that drips one) could hold a receive for a multiple of its deadline. With kBlockOnce the rest
/// comes back as "want read" to the caller, who waits again for what is left of its deadline.
enum class TlsRead { kBlock, kNoWait, kBlockOnce };

/// A BIO over `fd` (not closed with it), whose reads wait as `*read_mode` says when they are made. The caller
/// keeps read_mode alive as long as the BIO. nullptr when OpenSSL cannot make one.
BIO* make_tls_socket_bio(int fd, TlsRead* read_mode);

}  // namespace forcelink
