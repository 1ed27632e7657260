// `flocktrack pki init DIR --agents N`: the DDS Security key store of a run,
// made with the `openssl` command-line tool. Layout (read by the
// transports when FLOCKTRACK_DDS_SECURITY=DIR, docs/security.md):
//   DIR/ca.cert.pem, DIR/ca.key.pem       one CA: identity CA and permissions CA
//   DIR/governance.xml, governance.p7s     the domain rules, signed by the CA
//   DIR/identities/NAME/cert.pem, key.pem  the participant's identity
//   DIR/identities/NAME/permissions.xml, permissions.p7s
// NAME: world, agent_0..agent_{N-1}, target (flocktrack target) and observer
// (may read everything and write nothing: monitoring and the tests).
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "flocktrack/transport/domain_ports.hpp"

namespace flocktrack::cli {
namespace {

namespace fs = std::filesystem;

const char* kHelp =
    "usage: flocktrack pki init DIR --agents N [--force]\n\n"
    "Creates a DDS Security key store in DIR with the openssl command-line tool: a CA\n"
    "(identity and permissions CA), one identity per participant (world, agent_0 ..\n"
    "agent_{N-1}, target, observer), the governance (unauthenticated participants not\n"
    "allowed; discovery, liveliness and all topic data encrypted) and one permissions\n"
    "document per identity (the world writes config/assignment/status/body/roster, agents\n"
    "join/state/control, target ft_target, observer nothing), each signed by the CA.\n"
    "Use it with FLOCKTRACK_DDS_SECURITY=DIR (docs/security.md).\n\n"
    "  --agents N   agent identities to create, 1..10000\n"
    "  --force      replace an existing key store in DIR\n";

struct UsageError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Runs openssl with `args` (no shell); throws with its output on failure.
void openssl(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv{"openssl"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c_argv;
  c_argv.reserve(argv.size() + 1);
  for (auto& a : argv) c_argv.push_back(a.data());
  c_argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("pki: fork failed");
  if (pid == 0) {
    std::FILE* out = std::fopen(log.c_str(), "a");
    if (out != nullptr) {
      ::dup2(::fileno(out), 1);
      ::dup2(::fileno(out), 2);
    }
    ::execvp("openssl", c_argv.data());
    std::perror("pki: cannot run openssl (install the Debian package openssl)");
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    std::string cmd;
    for (const auto& a : argv) cmd += (cmd.empty() ? "" : " ") + a;
    throw std::runtime_error("pki: '" + cmd + "' failed (exit " +
                             std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + "):\n" + text.str());
  }
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("pki: cannot write " + path.string());
}

// "YYYY-MM-DDThh:mm:ss" (UTC) of now + `days`.
std::string utc_date(int days) {
  const std::time_t t =
      std::chrono::system_clock::to_time_t(std::chrono::system_clock::now()) + static_cast<std::time_t>(days) * 86400;
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string domains_xml() {
  const auto range = transport::domain_ports::valid_domain_range();
  return "<domains><id_range><min>" + std::to_string(range.first) + "</min><max>" + std::to_string(range.last) +
         "</max></id_range></domains>";
}

// Every topic of every domain of the plan: authenticated participants only,
// discovery, liveliness, metadata and data encrypted (SROS2's defaults, less
// whole-message signing: topic data is already encrypted per submessage).
std::string governance_xml() {
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      )" +
         domains_xml() + R"(
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
}

std::string topics_xml(const std::vector<std::string>& topics) {
  std::string x = "<topics>";
  for (const auto& t : topics) x += "<topic>" + t + "</topic>";
  return x + "</topics><partitions><partition>*</partition></partitions>";
}

// Topic names with subtopics ("ft_body_a7", "ft_state_r0_0") are matched by
// the trailing '*' (fnmatch patterns, DDS Security 9.4.1.3).
std::vector<std::string> writes_of(const std::string& name) {
  if (name == "world") return {"ft_config", "ft_assignment", "ft_status", "ft_body*", "ft_roster"};
  if (name == "target") return {"ft_target"};
  if (name == "observer") return {};
  return {"ft_join", "ft_state*", "ft_control*"};  // agent_i
}

std::string subject_of(const std::string& name) { return "CN=flocktrack_" + name; }

std::string permissions_xml(const std::string& name) {
  const std::vector<std::string> writes = writes_of(name);
  std::string rule = "<allow_rule>" + domains_xml();
  if (!writes.empty()) rule += "<publish>" + topics_xml(writes) + "</publish>";
  rule += "<subscribe>" + topics_xml({"*"}) + "</subscribe></allow_rule>";
  return R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="flocktrack_)" +
         name + R"(">
      <subject_name>)" +
         subject_of(name) + R"(</subject_name>
      <validity><not_before>)" +
         utc_date(-1) + "</not_before><not_after>" + utc_date(3650) +
         R"(</not_after></validity>
      )" +
         rule + R"(
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
)";
}

// EC P-256 keys: both vendors' PKI-DH accept them, and they sign and agree
// much faster than RSA-2048 in the n-to-n handshakes of a run.
const std::vector<std::string> kNewKey{"-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes"};

void sign(const fs::path& dir, const fs::path& xml, const fs::path& p7s, const fs::path& log) {
  openssl({"smime", "-sign", "-text", "-in", xml.string(), "-out", p7s.string(), "-signer",
           (dir / "ca.cert.pem").string(), "-inkey", (dir / "ca.key.pem").string()},
          log);
}

void make_identity(const fs::path& dir, const std::string& name, int serial, const fs::path& log) {
  const fs::path id = dir / "identities" / name;
  fs::create_directories(id);
  const fs::path csr = id / "csr.pem";
  std::string subject = "/";  // appended: "/" + subject_of() draws a false -Wrestrict from GCC 12
  subject += subject_of(name);
  std::vector<std::string> req{"req", "-new"};
  req.insert(req.end(), kNewKey.begin(), kNewKey.end());
  req.insert(req.end(), {"-keyout", (id / "key.pem").string(), "-out", csr.string(), "-subj", subject});
  openssl(req, log);
  ::chmod((id / "key.pem").c_str(), 0600);
  openssl({"x509", "-req", "-in", csr.string(), "-CA", (dir / "ca.cert.pem").string(), "-CAkey",
           (dir / "ca.key.pem").string(), "-set_serial", std::to_string(serial), "-days", "3650", "-sha256", "-out",
           (id / "cert.pem").string()},
          log);
  fs::remove(csr);
  write_file(id / "permissions.xml", permissions_xml(name));
  sign(dir, id / "permissions.xml", id / "permissions.p7s", log);
}

int init(const fs::path& dir, int agents, bool force) {
  if (fs::exists(dir / "ca.cert.pem") && !force)
    throw UsageError("pki: " + dir.string() + " already holds a key store (ca.cert.pem); --force replaces it");
  if (force) {
    fs::remove_all(dir / "identities");
    for (const char* f : {"ca.cert.pem", "ca.key.pem", "governance.xml", "governance.p7s"}) fs::remove(dir / f);
  }
  fs::create_directories(dir);
  const fs::path log = dir / "openssl.log";
  fs::remove(log);
  std::vector<std::string> ca{"req", "-x509", "-new"};
  ca.insert(ca.end(), kNewKey.begin(), kNewKey.end());
  ca.insert(ca.end(), {"-keyout", (dir / "ca.key.pem").string(), "-out", (dir / "ca.cert.pem").string(), "-days",
                       "3650", "-sha256", "-subj", "/CN=flocktrack_ca"});
  openssl(ca, log);
  ::chmod((dir / "ca.key.pem").c_str(), 0600);
  write_file(dir / "governance.xml", governance_xml());
  sign(dir, dir / "governance.xml", dir / "governance.p7s", log);

  std::vector<std::string> names{"world", "target", "observer"};
  for (int i = 0; i < agents; ++i) names.push_back("agent_" + std::to_string(i));
  int serial = 1;
  for (const auto& name : names) make_identity(dir, name, ++serial, log);
  fs::remove(log);
  std::cout << "flocktrack pki: key store " << dir.string() << ": CA, governance, " << names.size()
            << " identities (world, target, observer, agent_0..agent_" << agents - 1 << ")\n"
            << "  use it with FLOCKTRACK_DDS_SECURITY=" << fs::absolute(dir).string() << "\n";
  return 0;
}

}  // namespace

int pki_command(int argc, const char* const* argv) {
  try {
    std::vector<std::string> args(argv, argv + argc);
    if (args.empty()) throw UsageError("pki: missing subcommand (init)");
    if (args[0] == "--help" || args[0] == "-h") {
      std::cout << kHelp;
      return 0;
    }
    if (args[0] != "init") throw UsageError("pki: unknown subcommand '" + args[0] + "' (only init)");
    std::string dir;
    int agents = -1;
    bool force = false;
    for (std::size_t i = 1; i < args.size(); ++i) {
      const std::string& a = args[i];
      if (a == "--help" || a == "-h") {
        std::cout << kHelp;
        return 0;
      }
      if (a == "--force") {
        force = true;
      } else if (a == "--agents") {
        if (i + 1 >= args.size()) throw UsageError("pki: --agents needs a value");
        const std::string v = args[++i];
        std::size_t used = 0;
        long n = -1;
        try {
          n = std::stol(v, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != v.size() || n < 1 || n > 10000) throw UsageError("pki: --agents must be 1..10000, got '" + v + "'");
        agents = static_cast<int>(n);
      } else if (!a.empty() && a[0] == '-') {
        throw UsageError("pki: unknown option '" + a + "'");
      } else if (dir.empty()) {
        dir = a;
      } else {
        throw UsageError("pki: one DIR only, got '" + dir + "' and '" + a + "'");
      }
    }
    if (dir.empty()) throw UsageError("pki: missing DIR");
    if (agents < 0) throw UsageError("pki: missing --agents N");
    return init(dir, agents, force);
  } catch (const UsageError& e) {
    std::cerr << "flocktrack " << e.what() << "\n\n" << kHelp;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "flocktrack " << e.what() << "\n";
    return 1;
  }
}

}  // namespace flocktrack::cli
