#include "channel_config.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <arpa/inet.h>
#include <netdb.h>
#include <sys/socket.h>

namespace frogger::client_detail {
namespace {

// 4 or 6 for an IP literal with a port ("127.0.0.1:50051", "[::1]:50051"), 0 otherwise.
int address_family(const std::string& address) {
  std::string host;
  if (!address.empty() && address.front() == '[') {
    const auto close = address.find(']');
    if (close == std::string::npos || close + 1 >= address.size() || address[close + 1] != ':') return 0;
    host = address.substr(1, close - 1);
    in6_addr v6{};
    return inet_pton(AF_INET6, host.c_str(), &v6) == 1 ? 6 : 0;
  }
  const auto colon = address.rfind(':');
  if (colon == std::string::npos || colon + 1 >= address.size()) return 0;
  host = address.substr(0, colon);
  in_addr v4{};
  return inet_pton(AF_INET, host.c_str(), &v4) == 1 ? 4 : 0;
}

// Splits "a,b,,c" into its non-empty entries.
std::vector<std::string> split_list(const std::string& list) {
  std::vector<std::string> entries;
  std::stringstream stream(list);
  for (std::string entry; std::getline(stream, entry, ',');) {
    if (!entry.empty()) entries.push_back(entry);
  }
  return entries;
}

// "host:port" or "[v6]:port" → host and port; false when there is no port.
bool split_host_port(const std::string& address, std::string& host, std::string& port) {
  if (!address.empty() && address.front() == '[') {
    const auto close = address.find(']');
    if (close == std::string::npos || close + 2 > address.size() || address[close + 1] != ':') return false;
    host = address.substr(1, close - 1);
    port = address.substr(close + 2);
  } else {
    const auto colon = address.rfind(':');
    if (colon == std::string::npos) return false;
    host = address.substr(0, colon);
    port = address.substr(colon + 1);
  }
  return !host.empty() && !port.empty();
}

// Every TCP address `host` resolves to, as "ipv4:a.b.c.d:port" / "ipv6:[..]:port", deduplicated
// in resolver order.
std::vector<ReplicaAddress> resolve(const std::string& host, const std::string& port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (getaddrinfo(host.c_str(), port.c_str(), &hints, &found) != 0) return {};
  std::vector<ReplicaAddress> replicas;
  for (const addrinfo* a = found; a != nullptr; a = a->ai_next) {
    char text[INET6_ADDRSTRLEN] = {};
    std::string target;
    if (a->ai_family == AF_INET) {
      const auto* v4 = reinterpret_cast<const sockaddr_in*>(a->ai_addr);
      if (inet_ntop(AF_INET, &v4->sin_addr, text, sizeof text) == nullptr) continue;
      target = "ipv4:" + std::string(text) + ":" + port;
    } else if (a->ai_family == AF_INET6) {
      const auto* v6 = reinterpret_cast<const sockaddr_in6*>(a->ai_addr);
      if (inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof text) == nullptr) continue;
      target = "ipv6:[" + std::string(text) + "]:" + port;
    } else {
      continue;
    }
    const bool seen = std::any_of(replicas.begin(), replicas.end(),
                                  [&](const ReplicaAddress& r) { return r.target == target; });
    if (!seen) replicas.push_back({target, host});
  }
  freeaddrinfo(found);
  return replicas;
}

}  // namespace

std::vector<ReplicaAddress> replica_addresses(const std::string& target) {
  if (!spans_replicas(target)) return {};
  std::vector<ReplicaAddress> replicas;
  if (target.rfind("ipv4:", 0) == 0 || target.rfind("ipv6:", 0) == 0) {
    const std::string scheme = target.substr(0, 5);
    for (const std::string& entry : split_list(target.substr(5))) replicas.push_back({scheme + entry, ""});
    return replicas;
  }
  if (target.find(',') != std::string::npos) {
    for (const std::string& entry : split_list(target)) {
      const int family = address_family(entry);
      if (family == 0) return {};  // resolver_target() refuses such a list
      replicas.push_back({(family == 6 ? "ipv6:" : "ipv4:") + entry, ""});
    }
    return replicas;
  }
  if (target.rfind("dns:", 0) == 0) {
    // dns:HOST:PORT, dns:///HOST:PORT or dns://AUTHORITY/HOST:PORT (the authority names a DNS
    // server; the system resolver is asked here, as for the other forms).
    std::string rest = target.substr(4);
    if (rest.rfind("//", 0) == 0) {
      const auto slash = rest.find('/', 2);
      if (slash == std::string::npos) return {};
      rest = rest.substr(slash + 1);
    }
    std::string host;
    std::string port;
    if (!split_host_port(rest, host, port)) return {};
    return resolve(host, port);
  }
  return {};
}

std::string resolver_target(const std::string& target) {
  if (target.find(',') == std::string::npos) return target;
  std::vector<std::string> addresses;
  std::stringstream stream(target);
  for (std::string address; std::getline(stream, address, ',');) {
    if (!address.empty()) addresses.push_back(address);
  }
  int family = 0;
  for (const std::string& address : addresses) {
    const int f = address_family(address);
    if (f == 0) {
      throw std::invalid_argument("ClientOptions.target: '" + address +
                                  "' in a replica list must be IP:PORT (use dns:///name:port for host names)");
    }
    if (family != 0 && f != family) {
      throw std::invalid_argument("ClientOptions.target: a replica list must not mix IPv4 and IPv6");
    }
    family = f;
  }
  std::string joined;
  for (const std::string& address : addresses) joined += (joined.empty() ? "" : ",") + address;
  return (family == 6 ? "ipv6:" : "ipv4:") + joined;
}

bool spans_replicas(const std::string& target) {
  return target.find(',') != std::string::npos || target.find(":/") != std::string::npos ||
         target.rfind("ipv4:", 0) == 0 || target.rfind("ipv6:", 0) == 0;
}

std::string service_config_json(const std::string& load_balancing, int max_attempts) {
  std::string config = R"({"loadBalancingConfig":[{")" + load_balancing + R"(":{}}])";
  if (max_attempts > 1) {
    config += R"(,"methodConfig":[{"name":[{"service":"frogger.v1.GraspService"}],"retryPolicy":{"maxAttempts":)" +
              std::to_string(max_attempts) +
              R"(,"initialBackoff":"0.1s","maxBackoff":"1s","backoffMultiplier":2,"retryableStatusCodes":["UNAVAILABLE"]}}])";
  }
  return config + "}";
}

}  // namespace frogger::client_detail
