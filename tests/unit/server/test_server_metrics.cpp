// ServerMetrics: Prometheus text with request counters, cumulative histograms and sampled state.
#include <gtest/gtest.h>

#include <string>

#include "server_metrics.hpp"

namespace frogger::server {
namespace {

bool contains(const std::string& text, const std::string& needle) {
  return text.find(needle) != std::string::npos;
}

TEST(ServerMetrics, RendersCountersHistogramsAndRuntimeState) {
  ServerMetrics metrics([] {
    RuntimeSnapshot snapshot;
    snapshot.queue_depth = 7;
    snapshot.robots_cached = 3;
    snapshot.cache_hits = 11;
    return snapshot;
  });
  metrics.record_request("Refine", "OK", 0.002);
  metrics.record_request("Refine", "OK", 0.2);
  metrics.record_request("Refine", "INVALID_ARGUMENT", 0.0001);
  metrics.record_candidate("refine", 0.03);
  EXPECT_EQ(metrics.request_count("Refine", "OK"), 2u);

  const std::string text = metrics.render_prometheus();
  EXPECT_TRUE(contains(text, "# TYPE frogger_requests_total counter"));
  EXPECT_TRUE(contains(text, "frogger_requests_total{method=\"Refine\",code=\"OK\"} 2"));
  EXPECT_TRUE(contains(text, "frogger_requests_total{method=\"Refine\",code=\"INVALID_ARGUMENT\"} 1"));
  // Buckets are cumulative: 0.0001 ≤ 0.0005; 0.002 ≤ 0.0025; 0.2 ≤ 0.25.
  EXPECT_TRUE(contains(text, "frogger_request_duration_seconds_bucket{method=\"Refine\",le=\"0.0005\"} 1"));
  EXPECT_TRUE(contains(text, "frogger_request_duration_seconds_bucket{method=\"Refine\",le=\"0.0025\"} 2"));
  EXPECT_TRUE(contains(text, "frogger_request_duration_seconds_bucket{method=\"Refine\",le=\"0.1\"} 2"));
  EXPECT_TRUE(contains(text, "frogger_request_duration_seconds_bucket{method=\"Refine\",le=\"0.25\"} 3"));
  EXPECT_TRUE(contains(text, "frogger_request_duration_seconds_bucket{method=\"Refine\",le=\"+Inf\"} 3"));
  EXPECT_TRUE(contains(text, "frogger_request_duration_seconds_count{method=\"Refine\"} 3"));
  EXPECT_TRUE(contains(text, "frogger_candidate_duration_seconds_count{kind=\"refine\"} 1"));
  EXPECT_TRUE(contains(text, "frogger_queue_depth 7"));
  EXPECT_TRUE(contains(text, "frogger_models_cached{kind=\"robot\"} 3"));
  EXPECT_TRUE(contains(text, "frogger_cache_hits_total 11"));
}

}  // namespace
}  // namespace frogger::server
