#include "bind_pin.hpp"

#include <arpa/inet.h>
#include <dds/ddsrt/sockets.h>
#include <dlfcn.h>

#include <cstring>

namespace flocktrack::transport::cyclonedds_impl {
namespace {

// Per thread, so a pin never leaks into another thread's sockets.
thread_local bool t_pinned = false;
thread_local in_addr t_address{};
thread_local int t_rewritten = 0;

}  // namespace

std::optional<in_addr> pinned_address(const ParticipantConfig& config) {
  if (config.multicast) return std::nullopt;
  const std::string a = config.interface_address == "lo" ? "127.0.0.1" : config.interface_address;
  in_addr address{};
  if (::inet_pton(AF_INET, a.c_str(), &address) != 1) return std::nullopt;
  return address;
}

BindPin::BindPin(std::optional<in_addr> address) : active_(address.has_value()), count_at_start_(t_rewritten) {
  if (active_) {
    t_pinned = true;
    t_address = *address;
  }
}

BindPin::~BindPin() {
  if (active_) t_pinned = false;
}

int BindPin::count() const { return t_rewritten - count_at_start_; }

}  // namespace flocktrack::transport::cyclonedds_impl

// Takes the place of libddsc's ddsrt_bind (see bind_pin.hpp).
extern "C" dds_return_t ddsrt_bind(ddsrt_socket_t sock, const struct sockaddr* addr, socklen_t addrlen) {
  using Bind = dds_return_t (*)(ddsrt_socket_t, const struct sockaddr*, socklen_t);
  static const Bind real = reinterpret_cast<Bind>(::dlsym(RTLD_NEXT, "ddsrt_bind"));
  if (real == nullptr) return DDS_RETCODE_ERROR;
  namespace impl = flocktrack::transport::cyclonedds_impl;
  if (impl::t_pinned && addr != nullptr && addr->sa_family == AF_INET && addrlen >= sizeof(sockaddr_in)) {
    sockaddr_in pinned;
    std::memcpy(&pinned, addr, sizeof pinned);
    if (pinned.sin_addr.s_addr == htonl(INADDR_ANY)) {
      pinned.sin_addr = impl::t_address;
      ++impl::t_rewritten;
      return real(sock, reinterpret_cast<const sockaddr*>(&pinned), sizeof pinned);
    }
  }
  return real(sock, addr, addrlen);
}
