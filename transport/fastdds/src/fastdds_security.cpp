// DDS Security for the Fast DDS 2.9 backend: see fastdds_security.hpp.
// Property names: Fast DDS docs, "Security" / "Property policies".
#include "fastdds_security.hpp"

#include <stdexcept>

namespace flocktrack::transport::fastdds_impl {

std::optional<std::string> apply_dds_security(eprosima::fastdds::dds::DomainParticipantQos& qos,
                                              const ParticipantConfig& config, bool discovery_server) {
  const std::string store = security_store_from_environment();
  if (store.empty()) return std::nullopt;
  if (discovery_server)
    throw std::invalid_argument(
        "DDS security: Fast DDS 2.9's discovery-server client has no security (it came in Fast DDS 2.10); "
        "secured runs use simple discovery: unset FLOCKTRACK_FASTDDS_DISCOVERY_SERVER "
        "(and set FLOCKTRACK_FASTDDS_DISCOVERY=peers for flocktrack run)");
  const SecurityFiles f = security_files(store, config.name, config.domain_id);
  auto uri = [](const std::string& path) { return "file://" + path; };  // Fast DDS wants "file://" + path
  auto& p = qos.properties().properties();
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(f.ca));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(f.certificate));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(f.private_key));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(f.ca));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(f.governance));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(f.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  return f.identity;
}

}  // namespace flocktrack::transport::fastdds_impl
