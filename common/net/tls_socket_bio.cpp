#include "common/net/tls_socket_bio.hpp"

#include <sys/socket.h>

#include <cerrno>

namespace forcelink {
namespace {

bool retry_later(int error) {
  return error == EAGAIN || error == EWOULDBLOCK || error == EINTR;
}

int bio_write(BIO* b, const char* data, int length) {
  BIO_clear_retry_flags(b);
  const ssize_t n =
      ::send(static_cast<int>(BIO_get_fd(b, nullptr)), data, static_cast<std::size_t>(length), MSG_NOSIGNAL);
  if (n < 0 && retry_later(errno)) BIO_set_retry_write(b);
  return static_cast<int>(n);
}

int bio_read(BIO* b, char* data, int length) {
  BIO_clear_retry_flags(b);
  const auto* mode = static_cast<const TlsRead*>(BIO_get_data(b));
  const int flags = mode && *mode == TlsRead::kNoWait ? MSG_DONTWAIT : 0;
  const ssize_t n =
      ::recv(static_cast<int>(BIO_get_fd(b, nullptr)), data, static_cast<std::size_t>(length), flags);
  if (n < 0 && retry_later(errno)) BIO_set_retry_read(b);  // also SO_RCVTIMEO's end: the caller's deadline
  return static_cast<int>(n);
}

/// The socket BIO's own create, destroy and control (the descriptor, flush), with our read and write.
const BIO_METHOD* method() {
  static BIO_METHOD* const m = [] {
    BIO_METHOD* made =
        BIO_meth_new(BIO_get_new_index() | BIO_TYPE_SOURCE_SINK | BIO_TYPE_DESCRIPTOR, "forcelink socket");
    if (!made) return made;
    const BIO_METHOD* socket = BIO_s_socket();
    BIO_meth_set_create(made, BIO_meth_get_create(socket));
    BIO_meth_set_destroy(made, BIO_meth_get_destroy(socket));
    BIO_meth_set_ctrl(made, BIO_meth_get_ctrl(socket));
    BIO_meth_set_write(made, bio_write);
    BIO_meth_set_read(made, bio_read);
    return made;
  }();
  return m;
}

}  // namespace

BIO* make_tls_socket_bio(int fd, const TlsRead* read_mode) {
  const BIO_METHOD* m = method();
  BIO* b = m ? BIO_new(m) : nullptr;
  if (!b) return nullptr;
  BIO_set_fd(b, fd, BIO_NOCLOSE);
  BIO_set_data(b, const_cast<TlsRead*>(read_mode));
  return b;
}

}  // namespace forcelink
