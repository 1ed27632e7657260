// DDS Security for the Cyclone DDS 0.10 backend: see cyclonedds_security.hpp.
// XML: Cyclone's configuration reference, //CycloneDDS/Domain/Security.
#include "cyclonedds_security.hpp"

#include <string>

namespace flocktrack::transport::cyclonedds_impl {
namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else out += c;
  }
  return out;
}

}  // namespace

std::string security_xml(const SecurityFiles& f) {
  auto uri = [](const std::string& path) { return "file:" + xml_escape(path); };
  // Library names without path: Debian's libddsc also looks in
  // /usr/lib/<arch>/libddsc0debian/, where libddsc0debian puts the plugins.
  return "<CycloneDDS><Domain Id=\"any\"><Security>"
         "<Authentication>"
         "<Library path=\"dds_security_auth\" initFunction=\"init_authentication\" "
         "finalizeFunction=\"finalize_authentication\"/>"
         "<IdentityCA>" + uri(f.ca) + "</IdentityCA>"
         "<IdentityCertificate>" + uri(f.certificate) + "</IdentityCertificate>"
         "<PrivateKey>" + uri(f.private_key) + "</PrivateKey>"
         "</Authentication>"
         "<AccessControl>"
         "<Library path=\"dds_security_ac\" initFunction=\"init_access_control\" "
         "finalizeFunction=\"finalize_access_control\"/>"
         "<PermissionsCA>" + uri(f.ca) + "</PermissionsCA>"
         "<Governance>" + uri(f.governance) + "</Governance>"
         "<Permissions>" + uri(f.permissions) + "</Permissions>"
         "</AccessControl>"
         "<Cryptographic>"
         "<Library path=\"dds_security_crypto\" initFunction=\"init_crypto\" finalizeFunction=\"finalize_crypto\"/>"
         "</Cryptographic>"
         "</Security></Domain></CycloneDDS>";
}

std::string security_fragment_from_environment(const ParticipantConfig& config) {
  const std::string store = security_store_from_environment();
  if (store.empty()) return "";
  std::string fragment = ",";  // appended: "," + ... draws a false -Wrestrict from GCC 12
  fragment += security_xml(security_files(store, config.name, config.domain_id));
  return fragment;
}

}  // namespace flocktrack::transport::cyclonedds_impl
