#pragma once
// GraspService: the frogger.v1 gRPC service, a thin adapter (authentication happens before, in
// the transport: bearer_auth.hpp): validate → look up
// cached models → split into per-candidate jobs on the worker pool → stream or collect the
// outcomes. Every handler logs one line (request id, robot, object, candidates, status, time)
// and records its metrics. Uses the synchronous gRPC API: a handler thread blocks on its own
// request only, polling for client cancellation and deadlines while workers run its jobs.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <spdlog/logger.h>

#include "candidate_solver.hpp"
#include "concurrency_limit.hpp"
#include "frogger/v1/frogger.grpc.pb.h"
#include "model_registry.hpp"
#include "outcome_queue.hpp"
#include "server_metrics.hpp"
#include "worker_pool.hpp"

namespace frogger::server {

struct ServiceContext {
  std::shared_ptr<ModelRegistry> registry;
  std::shared_ptr<WorkerPool> pool;
  std::shared_ptr<CandidateSolver> solver;
  std::shared_ptr<ServerMetrics> metrics;
  std::shared_ptr<spdlog::logger> logger;
  /// Most unanswered candidates a RefineStream reads ahead; 0: 4 × worker threads.
  std::size_t stream_window = 0;
  /// Render calls in flight (ServerConfig::max_renders); null: one at a time.
  std::shared_ptr<ConcurrencyLimit> renders;
};

class GraspService final : public frogger::v1::GraspService::Service {
 public:
  explicit GraspService(ServiceContext context);

  grpc::Status RegisterRobot(grpc::ServerContext* context,
                             const frogger::v1::RegisterRobotRequest* request,
                             frogger::v1::RegisterRobotResponse* response) override;
  grpc::Status RegisterObject(grpc::ServerContext* context,
                              const frogger::v1::RegisterObjectRequest* request,
                              frogger::v1::RegisterObjectResponse* response) override;
  grpc::Status GetRobot(grpc::ServerContext* context, const frogger::v1::GetRobotRequest* request,
                        frogger::v1::RobotInfo* response) override;
  grpc::Status GetObject(grpc::ServerContext* context,
                         const frogger::v1::GetObjectRequest* request,
                         frogger::v1::ObjectInfo* response) override;
  grpc::Status ListModels(grpc::ServerContext* context,
                          const frogger::v1::ListModelsRequest* request,
                          frogger::v1::ListModelsResponse* response) override;
  grpc::Status Refine(grpc::ServerContext* context, const frogger::v1::RefineRequest* request,
                      frogger::v1::RefineResponse* response) override;
  grpc::Status RefineStream(
      grpc::ServerContext* context,
      grpc::ServerReaderWriter<frogger::v1::RefineStreamResponse,
                               frogger::v1::RefineStreamRequest>* stream) override;
  grpc::Status Generate(grpc::ServerContext* context,
                        const frogger::v1::GenerateRequest* request,
                        grpc::ServerWriter<frogger::v1::GenerateResponse>* writer) override;
  grpc::Status Evaluate(grpc::ServerContext* context, const frogger::v1::EvaluateRequest* request,
                        frogger::v1::EvaluateResponse* response) override;
  grpc::Status Render(grpc::ServerContext* context, const frogger::v1::RenderRequest* request,
                      frogger::v1::RenderResponse* response) override;

  /// Shutdown: from now on every new call is answered UNAVAILABLE at once ("shutting down");
  /// calls already inside a handler go on.
  void refuse_new_calls() { refusing_new_calls_ = true; }
  /// Calls inside a handler now (refused ones included while they are answered).
  std::size_t active_calls() const { return active_calls_.load(); }

 private:
  struct RequestLog;
  struct PreparedRequest;
  enum class JobKind { kRefine, kEvaluate, kGenerateTrial };

  template <typename Body>
  grpc::Status handle(const char* method, grpc::ServerContext* context, Body&& body);

  PreparedRequest prepare(const std::string& robot_id, const std::string& object_id,
                          const frogger::v1::Pose* object_pose,
                          const frogger::v1::RefineOptions& options, grpc::ServerContext* context,
                          RequestLog& log);
  WorkerPool::Job make_job(JobKind kind, std::shared_ptr<const CandidateJob> job,
                           std::shared_ptr<StopSignal> stop,
                           std::shared_ptr<OutcomeQueue> outcomes) const;
  grpc::Status run_batch(JobKind kind, grpc::ServerContext* context,
                         const PreparedRequest& prepared,
                         const google::protobuf::RepeatedPtrField<frogger::v1::Candidate>& candidates,
                         const char* candidates_field,
                         google::protobuf::RepeatedPtrField<frogger::v1::GraspResult>* results,
                         std::vector<Picture>* pictures = nullptr);

  ServiceContext ctx_;
  std::atomic<std::uint64_t> next_request_id_{1};
  std::atomic<bool> refusing_new_calls_{false};
  std::atomic<std::size_t> active_calls_{0};
};

}  // namespace frogger::server
