#pragma once
// virtualcan for tests. The plugin's TCP hub lives in the thread of the first device opened in
// the process, on the port of that device's URL; later devices on the same port join it. Each
// test executable takes its own free port, so tests running in parallel under ctest (and any
// drive simulator on the default port 35468) never share a bus.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>

namespace exo::hw::test {

/// A TCP port on 127.0.0.1 that was free a moment ago.
inline int FreeLocalPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  int port = 0;
  if (fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0) {
    port = ntohs(a.sin_port);
  }
  if (fd >= 0) {
    ::close(fd);
  }
  return port;
}

/// virtualcan interface name of channel `channel` (0 or 1) on `port`.
inline std::string VirtualCanInterface(int port, int channel = 0) {
  return "tcp://127.0.0.1:" + std::to_string(port) + "/can" + std::to_string(channel);
}

}  // namespace exo::hw::test
