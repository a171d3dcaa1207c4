// The DDS flags every service command shares (--domain, --dds-profile, --dds-profiles-file,
// --dds-security, --dds-identity, --dds-discovery-server, --dds-discovery-timeout).
#pragma once

#include "services/cli/flags.h"
#include "services/common/dds.h"

namespace btrl::cli {

inline void AddDdsFlags(Flags& f, dds::DdsOptions* o) {
  o->domain_id = dds::DomainFromEnvironment();
  f.Int("domain", &o->domain_id, "DDS domain id (default $BTRL_DDS_DOMAIN or 73)");
  f.String("dds-profile", &o->participant_profile,
           "DDS participant profile: btrl_local (one host, shared memory + loopback) | btrl_net (UDPv4 between hosts, shared memory inside one) | btrl_udp (UDPv4 only)");
  f.String("dds-profiles-file", &o->profiles_file, "QoS profile XML instead of the built-in deploy/dds/btrl_profiles.xml");
  f.String("dds-security", &o->security_dir,
           "DDS-Security: a `btrl pki init` directory (default $BTRL_DDS_SECURITY; unset: off)");
  f.String("dds-identity", &o->security_identity, "with --dds-security: this process's identity (default $BTRL_DDS_IDENTITY)");
  f.String("dds-discovery-server", &o->discovery_servers,
           "IP:PORT[,IP:PORT]: discover through `fastdds discovery` servers (the k-th started with -i k) instead of "
           "multicast (default $BTRL_DDS_DISCOVERY_SERVER; unset: multicast)");
  f.Double("dds-discovery-timeout", &o->discovery_timeout_s,
           "with a discovery server: seconds to wait for it to answer before failing");
  f.String("dds-peers", &o->peers,
           "IP[,IP]: announce to these hosts by unicast instead of multicast (this host too if others run here); "
           "works with --dds-security, which the discovery server does not (default $BTRL_DDS_PEERS)");
}

}  // namespace btrl::cli
