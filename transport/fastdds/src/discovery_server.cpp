// fork/exec of Debian's fast-discovery-server, pinned to one UDPv4 address.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "fastdds_settings.hpp"
#include "flocktrack/fastdds/fastdds_participant.hpp"

namespace flocktrack::transport::fastdds {
namespace {

// True when a UDPv4 socket of this host is bound to `port` (on any address).
// Read from /proc/net/udp rather than probed by bind(), which would hold the
// port for a moment and could make the server's own bind fail.
bool udp_port_bound(std::uint16_t port) {
  std::ifstream table("/proc/net/udp");
  std::string line;
  std::getline(table, line);  // header
  while (std::getline(table, line)) {
    // "  sl  local_address rem_address ...": local_address is ADDR:PORT in hex.
    std::istringstream fields(line);
    std::string slot, local;
    fields >> slot >> local;
    const auto colon = local.find(':');
    if (colon != std::string::npos && std::stoul(local.substr(colon + 1), nullptr, 16) == port) return true;
  }
  return false;
}

// The server's XML, created 0600 under a unique name (never through a
// planted symlink).
std::string write_xml(const std::string& text, std::uint16_t port) {
  const char* tmp = std::getenv("TMPDIR");
  std::string path = std::string(tmp != nullptr && *tmp ? tmp : "/tmp") + "/flocktrack-fastdds-server-" +
                     std::to_string(port) + "-XXXXXX.xml";
  const int fd = ::mkstemps(path.data(), 4);
  if (fd < 0) throw std::runtime_error("fastdds: cannot create " + path + ": " + std::strerror(errno));
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  ::close(fd);
  if (!ok) {
    ::unlink(path.c_str());
    throw std::runtime_error("fastdds: cannot write " + path);
  }
  return path;
}

void reap(pid_t pid, int grace_ms) {
  ::kill(pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(grace_ms);
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid || r < 0) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
}

// The server's UDP send and receive buffers. The one server receives and
// re-sends the discovery data of every client of a run, and the clients
// start together: 4 MiB rather than the OS default (208 KiB here), like the
// world's receive buffer (world/src/main.cpp), so such a burst is queued
// rather than dropped. 4 MiB is net.core.rmem_max here; the kernel caps a
// larger request.
constexpr int kServerSocketBufferBytes = 4 << 20;

// UDPv4 only (no SHM), allow-listed to `address`; user traffic on port+1.
// No writer liveliness protocol, as on the clients (Tuning::wlp): with it the
// server sent every client ~10 ACKNACKs a second for a liveliness writer the
// client does not have (1,200 datagrams/s at 120 agents, 13 % of a join's).
std::string server_xml(const std::string& address, std::uint16_t port) {
  const std::string a = address, p = std::to_string(port), u = std::to_string(port + 1);
  const std::string buffer = std::to_string(kServerSocketBufferBytes);
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>flocktrack_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>)" + buffer + R"(</sendBufferSize>
        <receiveBufferSize>)" + buffer + R"(</receiveBufferSize>
        <interfaceWhiteList><address>)" + a + R"(</address></interfaceWhiteList>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="flocktrack_discovery_server" is_default_profile="true">
      <rtps>
        <userTransports><transport_id>flocktrack_udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <defaultUnicastLocatorList>
          <locator><udpv4><address>)" + a + R"(</address><port>)" + u + R"(</port></udpv4></locator>
        </defaultUnicastLocatorList>
        <builtin>
          <discovery_config><discoveryProtocol>SERVER</discoveryProtocol></discovery_config>
          <use_WriterLivelinessProtocol>false</use_WriterLivelinessProtocol>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>)" + a + R"(</address><port>)" + p + R"(</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
)";
}

}  // namespace

pid_t start_discovery_server(const std::string& address_in, std::uint16_t port) {
  const char* exe = "/usr/bin/fast-discovery-server";
  if (::access(exe, X_OK) != 0) throw std::runtime_error(std::string("fastdds: ") + exe + " not found (apt install fastdds-tools)");
  const std::string address = fastdds_impl::resolve_ipv4(address_in.empty() ? "127.0.0.1" : address_in);
  const std::string port_s = std::to_string(port);
  if (udp_port_bound(port)) throw std::runtime_error("fastdds: discovery server port " + port_s + " is busy");
  const std::string xml = write_xml(server_xml(address, port), port);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::unlink(xml.c_str());
    throw std::runtime_error(std::string("fastdds: fork failed: ") + std::strerror(errno));
  }
  if (pid == 0) {
    // Dies with the process that started it (the launcher), however that one dies.
    if (::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || ::getppid() != parent) ::_exit(127);
    const int null = ::open("/dev/null", O_RDWR);
    if (null >= 0) {
      ::dup2(null, STDIN_FILENO);
      ::dup2(null, STDOUT_FILENO);  // it prints a banner and waits for ^C
    }
    // The server relays every client's discovery data: on a saturated host it
    // must not starve behind its own clients. (Ignored without privileges.)
    (void)::setpriority(PRIO_PROCESS, 0, -10);
    ::execl(exe, exe, "-i", "0", "-l", address.c_str(), "-p", port_s.c_str(), "-x", xml.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Once it listens on its port it has read the XML: remove it then, so that
  // nothing is left behind however the run ends (even if this process is
  // killed later).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  bool listening = false, exited = false;
  while (!listening && !exited && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    int status = 0;
    exited = ::waitpid(pid, &status, WNOHANG) == pid;
    listening = !exited && udp_port_bound(port);
  }
  ::unlink(xml.c_str());
  if (exited) throw std::runtime_error("fastdds: fast-discovery-server exited at start (port " + port_s + " busy?)");
  if (!listening) {
    reap(pid, 1000);
    throw std::runtime_error("fastdds: fast-discovery-server did not open port " + port_s + " within 10 s");
  }
  return pid;
}

void stop_discovery_server(pid_t pid, int grace_ms) {
  if (pid > 0) reap(pid, grace_ms);
}

}  // namespace flocktrack::transport::fastdds
