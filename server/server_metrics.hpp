#pragma once
// ServerMetrics: the operator's view of a running server, rendered in the Prometheus text
// exposition format (version 0.0.4). Event counters and histograms are recorded as requests run;
// state (queue depth, cache contents) is sampled from a callback at scrape time.

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace frogger::server {

/// State sampled when the metrics are scraped.
struct RuntimeSnapshot {
  std::uint64_t queue_depth = 0;  ///< candidates waiting for a worker
  std::uint64_t queue_limit = 0;
  std::uint64_t workers = 0;
  std::uint64_t workers_busy = 0;
  std::uint64_t renders_in_flight = 0;  ///< Render calls holding a permit (--max-renders)
  std::uint64_t render_limit = 0;
  std::uint64_t robots_cached = 0;
  std::uint64_t objects_cached = 0;
  std::uint64_t cache_bytes = 0;         ///< registered (evictable) models, estimated
  std::uint64_t pinned_cache_bytes = 0;  ///< built-in models, estimated
  std::uint64_t cache_budget_bytes = 0;
  std::uint64_t cache_hits = 0;    ///< model lookups served from the cache
  std::uint64_t cache_misses = 0;  ///< lookups that built a model or found nothing
  std::uint64_t cache_evictions = 0;
  std::uint64_t auth_rejections = 0;  ///< calls refused by the transport's token check
  std::uint64_t unparseable_requests = 0;  ///< request messages that were not valid protobuf
  bool overloaded = false;  ///< health of frogger.v1.GraspService is NOT_SERVING for load
  bool draining = false;    ///< a stop signal came: health NOT_SERVING, shutdown pending
};

class ServerMetrics {
 public:
  /// Upper bounds (s) of the latency histogram buckets (+Inf is implicit).
  static constexpr std::array<double, 16> kLatencyBuckets = {
      0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1,
      0.25,   0.5,   1.0,    2.5,   5.0,  10.0,  30.0, 60.0};

  explicit ServerMetrics(std::function<RuntimeSnapshot()> sample_runtime = {})
      : sample_runtime_(std::move(sample_runtime)) {}

  void set_runtime_sampler(std::function<RuntimeSnapshot()> sample_runtime);

  /// One finished RPC: `method` like "Refine", `code` like "OK" or "INVALID_ARGUMENT".
  void record_request(std::string_view method, std::string_view code, double seconds);
  /// One finished per-candidate job: `kind` "refine", "evaluate" or "generate_trial".
  void record_candidate(std::string_view kind, double seconds);

  std::uint64_t request_count(std::string_view method, std::string_view code) const;

  /// The whole exposition text.
  std::string render_prometheus() const;

 private:
  struct Histogram {
    std::array<std::uint64_t, kLatencyBuckets.size()> bucket_counts{};  // non-cumulative
    std::uint64_t count = 0;
    double sum = 0.0;
    void observe(double value);
  };

  mutable std::mutex mutex_;
  std::function<RuntimeSnapshot()> sample_runtime_;
  std::map<std::pair<std::string, std::string>, std::uint64_t> requests_;  // (method, code)
  std::map<std::string, Histogram> request_latency_;                       // method
  std::map<std::string, Histogram> candidate_latency_;                     // kind
};

}  // namespace frogger::server
