#include "server_metrics.hpp"

#include <sstream>

namespace frogger::server {

namespace {

void write_histogram(std::ostringstream& out, const std::string& name, const std::string& label,
                     const std::string& label_value, const std::array<std::uint64_t, 16>& counts,
                     std::uint64_t count, double sum) {
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    cumulative += counts[i];
    out << name << "_bucket{" << label << "=\"" << label_value << "\",le=\""
        << ServerMetrics::kLatencyBuckets[i] << "\"} " << cumulative << '\n';
  }
  out << name << "_bucket{" << label << "=\"" << label_value << "\",le=\"+Inf\"} " << count
      << '\n';
  out << name << "_sum{" << label << "=\"" << label_value << "\"} " << sum << '\n';
  out << name << "_count{" << label << "=\"" << label_value << "\"} " << count << '\n';
}

void write_scalar(std::ostringstream& out, const char* name, const char* type, const char* help,
                  std::uint64_t value) {
  out << "# HELP " << name << ' ' << help << '\n'
      << "# TYPE " << name << ' ' << type << '\n'
      << name << ' ' << value << '\n';
}

}  // namespace

void ServerMetrics::Histogram::observe(double value) {
  for (std::size_t i = 0; i < kLatencyBuckets.size(); ++i) {
    if (value <= kLatencyBuckets[i]) {
      ++bucket_counts[i];
      break;
    }
  }
  ++count;
  sum += value;
}

void ServerMetrics::set_runtime_sampler(std::function<RuntimeSnapshot()> sample_runtime) {
  std::lock_guard lock(mutex_);
  sample_runtime_ = std::move(sample_runtime);
}

void ServerMetrics::record_request(std::string_view method, std::string_view code,
                                   double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{std::string(method), std::string(code)}];
  request_latency_[std::string(method)].observe(seconds);
}

void ServerMetrics::record_candidate(std::string_view kind, double seconds) {
  std::lock_guard lock(mutex_);
  candidate_latency_[std::string(kind)].observe(seconds);
}

std::uint64_t ServerMetrics::request_count(std::string_view method, std::string_view code) const {
  std::lock_guard lock(mutex_);
  auto it = requests_.find({std::string(method), std::string(code)});
  return it == requests_.end() ? 0 : it->second;
}

std::string ServerMetrics::render_prometheus() const {
  std::function<RuntimeSnapshot()> sampler;
  {
    std::lock_guard lock(mutex_);
    sampler = sample_runtime_;
  }
  // Sample outside our lock: the sampler takes the pool's and the cache's locks.
  const RuntimeSnapshot runtime = sampler ? sampler() : RuntimeSnapshot{};

  std::ostringstream out;
  out.precision(9);
  {
    std::lock_guard lock(mutex_);
    out << "# HELP frogger_requests_total Finished RPCs by method and gRPC status code.\n"
        << "# TYPE frogger_requests_total counter\n";
    for (const auto& [key, value] : requests_) {
      out << "frogger_requests_total{method=\"" << key.first << "\",code=\"" << key.second
          << "\"} " << value << '\n';
    }
    out << "# HELP frogger_request_duration_seconds RPC latency by method.\n"
        << "# TYPE frogger_request_duration_seconds histogram\n";
    for (const auto& [method, histogram] : request_latency_) {
      write_histogram(out, "frogger_request_duration_seconds", "method", method,
                      histogram.bucket_counts, histogram.count, histogram.sum);
    }
    out << "# HELP frogger_candidate_duration_seconds Worker time per candidate job by kind.\n"
        << "# TYPE frogger_candidate_duration_seconds histogram\n";
    for (const auto& [kind, histogram] : candidate_latency_) {
      write_histogram(out, "frogger_candidate_duration_seconds", "kind", kind,
                      histogram.bucket_counts, histogram.count, histogram.sum);
    }
  }
  write_scalar(out, "frogger_queue_depth", "gauge", "Candidates waiting for a worker.",
               runtime.queue_depth);
  write_scalar(out, "frogger_queue_limit", "gauge", "Most candidates that may wait.",
               runtime.queue_limit);
  write_scalar(out, "frogger_workers", "gauge", "Worker threads.", runtime.workers);
  write_scalar(out, "frogger_workers_busy", "gauge", "Worker threads running a candidate.",
               runtime.workers_busy);
  write_scalar(out, "frogger_renders_in_flight", "gauge", "Render calls being drawn or queued.",
               runtime.renders_in_flight);
  write_scalar(out, "frogger_render_limit", "gauge", "Most Render calls in flight (--max-renders).",
               runtime.render_limit);
  out << "# HELP frogger_models_cached Models in the cache by kind.\n"
      << "# TYPE frogger_models_cached gauge\n"
      << "frogger_models_cached{kind=\"robot\"} " << runtime.robots_cached << '\n'
      << "frogger_models_cached{kind=\"object\"} " << runtime.objects_cached << '\n';
  out << "# HELP frogger_cache_bytes Estimated bytes charged to --cache-mb: registered models, builds in flight, scenes and workspaces (pinned: built-in models, outside the budget).\n"
      << "# TYPE frogger_cache_bytes gauge\n"
      << "frogger_cache_bytes{pinned=\"false\"} " << runtime.cache_bytes << '\n'
      << "frogger_cache_bytes{pinned=\"true\"} " << runtime.pinned_cache_bytes << '\n';
  write_scalar(out, "frogger_cache_budget_bytes", "gauge",
               "Budget of the registered (evictable) models.", runtime.cache_budget_bytes);
  write_scalar(out, "frogger_cache_hits_total", "counter", "Model lookups served from the cache.",
               runtime.cache_hits);
  write_scalar(out, "frogger_cache_misses_total", "counter",
               "Model lookups that had to build a model or found nothing.", runtime.cache_misses);
  write_scalar(out, "frogger_cache_evictions_total", "counter",
               "Registered models evicted under the memory budget.", runtime.cache_evictions);
  write_scalar(out, "frogger_auth_rejections_total", "counter",
               "Calls refused by the bearer-token check before reaching a handler.",
               runtime.auth_rejections);
  write_scalar(out, "frogger_unparseable_requests_total", "counter",
               "Requests answered INVALID_ARGUMENT because their message was not valid protobuf "
               "(no handler ran).",
               runtime.unparseable_requests);
  write_scalar(out, "frogger_overloaded", "gauge",
               "1 while the work queue is saturated (health of frogger.v1.GraspService is "
               "NOT_SERVING).",
               runtime.overloaded ? 1 : 0);
  write_scalar(out, "frogger_draining", "gauge",
               "1 after a stop signal: health NOT_SERVING, shutting down after the drain period.",
               runtime.draining ? 1 : 0);
  return out.str();
}

}  // namespace frogger::server
