#include "channel_config.hpp"

#include <sstream>
#include <stdexcept>
#include <vector>

#include <arpa/inet.h>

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

}  // namespace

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
