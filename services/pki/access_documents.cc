#include "services/pki/access_documents.h"

#include <ctime>
#include <sstream>

namespace btrl::pki {
namespace {

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

void Domains(std::ostringstream& x, int min, int max, const char* indent) {
  x << indent << "<domains>\n"
    << indent << "  <id_range><min>" << min << "</min><max>" << max << "</max></id_range>\n"
    << indent << "</domains>\n";
}

void TopicList(std::ostringstream& x, const char* element, const std::vector<std::string>& topics) {
  if (topics.empty()) return;
  x << "        <" << element << ">\n          <topics>\n";
  for (const auto& t : topics) x << "            <topic>" << Escape(t) << "</topic>\n";
  x << "          </topics>\n        </" << element << ">\n";
}

}  // namespace

std::string XmlDateTime(int64_t unix_seconds) {
  std::time_t t = static_cast<std::time_t>(unix_seconds);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

std::string GovernanceXml(const GovernanceOptions& o) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<!-- btrl sweep governance (DDS-Security 1.1), written by `btrl pki init`. -->\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
       "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
       "omg_shared_ca_governance.xsd\">\n"
       "  <domain_access_rules>\n"
       "    <domain_rule>\n";
  Domains(x, o.domain_min, o.domain_max, "      ");
  x << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
       "      <enable_join_access_control>true</enable_join_access_control>\n"
       "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
       "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
       "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
       "      <topic_access_rules>\n"
       "        <topic_rule>\n"
       "          <topic_expression>" << kProtectedTopics << "</topic_expression>\n"
       "          <enable_discovery_protection>true</enable_discovery_protection>\n"
       "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
       "          <enable_read_access_control>true</enable_read_access_control>\n"
       "          <enable_write_access_control>true</enable_write_access_control>\n"
       "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
       "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
       "        </topic_rule>\n"
       "      </topic_access_rules>\n"
       "    </domain_rule>\n"
       "  </domain_access_rules>\n"
       "</dds>\n";
  return x.str();
}

std::string PermissionsXml(const PermissionsOptions& o) {
  const TopicGrants g = GrantsFor(o.role);
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
       "<!-- btrl permissions for role " << RoleName(o.role) << ", written by `btrl pki issue`. -->\n"
       "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
       "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
       "omg_shared_ca_permissions.xsd\">\n"
       "  <permissions>\n"
       "    <grant name=\"" << Escape(o.grant_name) << "\">\n"
       "      <subject_name>" << Escape(o.subject_name) << "</subject_name>\n"
       "      <validity>\n"
       "        <not_before>" << XmlDateTime(o.not_before) << "</not_before>\n"
       "        <not_after>" << XmlDateTime(o.not_after) << "</not_after>\n"
       "      </validity>\n";
  if (!g.publish.empty() || !g.subscribe.empty()) {
    x << "      <allow_rule>\n";
    Domains(x, o.domain_min, o.domain_max, "        ");
    TopicList(x, "publish", g.publish);
    TopicList(x, "subscribe", g.subscribe);
    x << "      </allow_rule>\n";
  }
  x << "      <default>DENY</default>\n"
       "    </grant>\n"
       "  </permissions>\n"
       "</dds>\n";
  return x.str();
}

}  // namespace btrl::pki
