// The OpenIGTLink peer (built only when OpenIGTLink was found: see bench/CMakeLists.txt).
#include <igtlClientSocket.h>
#include <igtlMessageHeader.h>
#include <igtlServerSocket.h>
#include <igtlTransformMessage.h>

#include <atomic>
#include <thread>
#include <vector>

#include "peers.hpp"

namespace forcelink::bench {

namespace {
// Receives one TRANSFORM message: header, then body, then unpack (with its CRC check, as a peer would).
bool receive_transform(igtl::Socket* socket, igtl::MessageHeader::Pointer& header,
                       igtl::TransformMessage::Pointer& body) {
  header->InitPack();
  if (socket->Receive(header->GetPackPointer(), header->GetPackSize()) != header->GetPackSize()) return false;
  header->Unpack();
  body->SetMessageHeader(header);
  body->AllocatePack();
  if (socket->Receive(body->GetPackBodyPointer(), body->GetPackBodySize()) != body->GetPackBodySize())
    return false;
  body->Unpack(1);
  return true;
}
}  // namespace

json openigtlink_ping_pong(double seconds) {
  igtl::ServerSocket::Pointer server = igtl::ServerSocket::New();
  int port = 0;
  for (port = 18944; port < 19944 && server->CreateServer(port) != 0; ++port) {
  }
  std::atomic<bool> done{false};
  std::thread echo([&] {
    igtl::ClientSocket::Pointer peer = server->WaitForConnection(5000);
    if (!peer) return;
    auto header = igtl::MessageHeader::New();
    auto in = igtl::TransformMessage::New();
    auto out = igtl::TransformMessage::New();
    out->SetDeviceName("slave");
    igtl::Matrix4x4 m;
    igtl::IdentityMatrix(m);
    while (!done.load() && receive_transform(peer, header, in)) {
      out->SetMatrix(m);
      out->Pack();
      peer->Send(out->GetPackPointer(), out->GetPackSize());
    }
    peer->CloseSocket();
  });
  igtl::ClientSocket::Pointer client = igtl::ClientSocket::New();
  client->ConnectToServer("127.0.0.1", port);
  auto header = igtl::MessageHeader::New();
  auto in = igtl::TransformMessage::New();
  auto out = igtl::TransformMessage::New();
  out->SetDeviceName("master");
  igtl::Matrix4x4 m;
  igtl::IdentityMatrix(m);
  LatencyHistogram rtt;
  int frame_bytes = 0;
  const std::uint64_t start = monotonic_ns();
  for (Deadline d(seconds); !d.passed();) {
    const std::uint64_t t0 = monotonic_ns();
    out->SetMatrix(m);
    out->Pack();
    frame_bytes = out->GetPackSize();
    client->Send(out->GetPackPointer(), out->GetPackSize());
    if (!receive_transform(client, header, in)) break;
    rtt.add(monotonic_ns() - t0);
  }
  const double elapsed = static_cast<double>(monotonic_ns() - start) * 1e-9;
  done.store(true);
  client->CloseSocket();
  echo.join();
  server->CloseSocket();
  json j = distribution_us(rtt);
  j["round_trips_per_s"] = static_cast<double>(rtt.count()) / elapsed;
  j["frame_bytes"] = frame_bytes;
  return j;
}

}  // namespace forcelink::bench
