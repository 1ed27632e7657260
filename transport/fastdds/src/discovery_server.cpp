// fork/exec of Debian's fast-discovery-server, pinned to one UDPv4 address.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "fastdds_settings.hpp"
#include "flocktrack/fastdds/fastdds_participant.hpp"

namespace flocktrack::transport::fastdds {
namespace {

std::mutex g_mutex;
std::map<pid_t, std::string> g_xml_files;

void forget(pid_t pid) {
  std::lock_guard<std::mutex> lock(g_mutex);
  const auto it = g_xml_files.find(pid);
  if (it == g_xml_files.end()) return;
  ::unlink(it->second.c_str());
  g_xml_files.erase(it);
}

// UDPv4 only (no SHM), allow-listed to `address`; user traffic on port+1.
std::string server_xml(const std::string& address, std::uint16_t port) {
  const std::string a = address, p = std::to_string(port), u = std::to_string(port + 1);
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>flocktrack_udp</transport_id>
        <type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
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
  const char* tmp = std::getenv("TMPDIR");
  const std::string xml = std::string(tmp != nullptr && *tmp ? tmp : "/tmp") + "/flocktrack-fastdds-server-" +
                          std::to_string(::getpid()) + "-" + std::to_string(port) + ".xml";
  {
    std::ofstream f(xml);
    f << server_xml(address, port);
    if (!f) throw std::runtime_error("fastdds: cannot write " + xml);
  }
  const std::string port_s = std::to_string(port);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fastdds: fork failed: ") + std::strerror(errno));
  if (pid == 0) {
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
  // Give it a moment and make sure it did not die on a busy port.
  for (int i = 0; i < 20; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      ::unlink(xml.c_str());
      throw std::runtime_error("fastdds: fast-discovery-server exited at start (port " + port_s + " busy?)");
    }
  }
  std::lock_guard<std::mutex> lock(g_mutex);
  g_xml_files[pid] = xml;  // removed by stop_discovery_server
  return pid;
}

void stop_discovery_server(pid_t pid, int grace_ms) {
  if (pid <= 0) return;
  ::kill(pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(grace_ms);
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid || r < 0) {
      forget(pid);
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  forget(pid);
}

}  // namespace flocktrack::transport::fastdds
