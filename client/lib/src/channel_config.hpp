#pragma once
// How the client's channel reaches replicas: the resolver target for a replica list and the
// service config (load balancing + retry on UNAVAILABLE).

#include <string>
#include <vector>

namespace frogger::client_detail {

/// "a:1,b:2" (IP literals of one family) → "ipv4:a:1,b:2" / "ipv6:[..]:1,[..]:2"; any other
/// target (HOST:PORT, dns:///..., unix:...) unchanged. std::invalid_argument for a list that
/// mixes families or holds a host name (gRPC's static resolvers take IP literals only).
std::string resolver_target(const std::string& target);

/// True for a replica list or a resolver URI (scheme:…), which may name many replicas; false
/// for a single HOST:PORT.
bool spans_replicas(const std::string& target);

/// The gRPC service config JSON: `load_balancing` over every resolved address and a retry
/// policy for UNAVAILABLE on every frogger.v1.GraspService method (`max_attempts` in [1, 5]).
std::string service_config_json(const std::string& load_balancing, int max_attempts);

/// One replica as its own channel target ("ipv4:10.0.0.7:50051"), and the host name a TLS
/// certificate of it names (empty for an IP literal target).
struct ReplicaAddress {
  std::string target;
  std::string host_name;
};

/// Every replica `target` names, each a target of its own: the entries of a replica list or of
/// an ipv4:/ipv6: URI, and every address a dns: URI's host resolves to now (getaddrinfo, so a
/// Kubernetes headless Service gives its ready pods). Empty for a single HOST:PORT (one server
/// behind pick_first), for resolvers the client cannot enumerate (unix:, xds:, ...) and for a
/// name that does not resolve. A model a replica lacks is registered on each of these.
std::vector<ReplicaAddress> replica_addresses(const std::string& target);

}  // namespace frogger::client_detail
