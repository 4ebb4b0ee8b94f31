#include "grasp_service.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <optional>
#include <semaphore>
#include <thread>
#include <utility>
#include <vector>

#include <google/protobuf/unknown_field_set.h>

#include "common/error.hpp"
#include "error_details.hpp"
#include "frogger/v1/status_code_name.h"
#include "grasp_simulator.hpp"
#include "outcome_queue.hpp"
#include "proto_conversions.hpp"

namespace frogger::server {

namespace v1 = frogger::v1;
using Clock = std::chrono::steady_clock;

namespace {

// How often a waiting handler looks for client cancellation.
constexpr std::chrono::milliseconds kPollInterval{5};

/// A status to return from deep inside a handler (NOT_FOUND, RESOURCE_EXHAUSTED, ...).
struct RpcError : std::exception {
  explicit RpcError(grpc::Status s) : status(std::move(s)) {}
  const char* what() const noexcept override { return "rpc error"; }
  grpc::Status status;
};

const char* kind_name(int kind) {
  static constexpr const char* kNames[] = {"refine", "evaluate", "generate_trial"};
  return kNames[kind];
}

grpc::Status invalid_argument(const std::string& message) {
  return {grpc::StatusCode::INVALID_ARGUMENT, message};
}

// The request's deadline on the steady clock (max() when the client set none or one more than
// a year away). Computed in double seconds and clamped before any conversion to a time point, so
// that no deadline a client can send overflows the clock's representation.
Clock::time_point steady_deadline(const grpc::ServerContext& context) {
  const double remaining_s =
      std::chrono::duration<double>(context.deadline() - std::chrono::system_clock::now()).count();
  if (!(remaining_s < 365.0 * 86400.0)) return Clock::time_point::max();
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(std::max(remaining_s, 0.0)));
}

// Now plus `seconds` (already validated to at most kMaxDurationSeconds) on the steady clock.
Clock::time_point steady_after(double seconds) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>(std::clamp(seconds, 0.0, kMaxDurationSeconds)));
}

// Records `status` as candidate `index`'s own error in its result (fault isolation: the other
// candidates keep theirs).
void set_candidate_error(v1::GraspResult* result, std::uint32_t index, const grpc::Status& status,
                         const std::string& field) {
  result->Clear();
  result->set_candidate_index(index);
  result->mutable_error()->set_code(static_cast<int>(status.error_code()));
  result->mutable_error()->set_message(field + "[" + std::to_string(index) + "]: " +
                                       status.error_message());
}

// Ids are "sha256:" and 64 hex digits, or a built-in's short name. Longer ones are refused
// before they are echoed into a status message (trailers beyond gRPC's metadata limit would
// reach the client as RESOURCE_EXHAUSTED instead of this answer) or a log line.
constexpr std::size_t kMaxModelIdLength = 256;

void require_model_id(const std::string& id, const char* field) {
  require(!id.empty(), std::string(field) + ": must not be empty");
  require(id.size() <= kMaxModelIdLength, std::string(field) + ": longer than " +
                                              std::to_string(kMaxModelIdLength) + " characters (" +
                                              std::to_string(id.size()) + ")");
}

// A registration whose client has gone (or the server's shutdown deadline cancelled it) does
// not start building: at shutdown, queued registrations are dropped instead of delaying exit.
grpc::Status cancelled_before_build() {
  return {grpc::StatusCode::CANCELLED, "cancelled before the model was built"};
}

// Polled between a registration's build stages: the client cancelled, or its deadline passed.
CancelCheck registration_cancelled(grpc::ServerContext* context) {
  return [context] {
    return context->IsCancelled() || context->deadline() <= std::chrono::system_clock::now();
  };
}

// RefineStream tells a message that does not parse from the end of the stream (the synchronous
// API's Read returns false for both): protobuf's ParseFrom* clears the message before parsing,
// so a mark left in its unknown fields before Read survives only when nothing was parsed.
// (A message gRPC could not even hand to the parser, e.g. one that fails decompression, still
// reads as the end of the stream; so would bytes crafted to hold exactly the mark before
// failing, which can only end the sender's own stream early.)
constexpr int kUnreadMarkField = 536870911;  // the largest field number; no real field uses it
constexpr std::uint64_t kUnreadMarkValue = 0x66726f6767657221;  // "frogger!"

void mark_unread(v1::RefineStreamRequest& message) {
  message.Clear();
  message.GetReflection()->MutableUnknownFields(&message)->AddVarint(kUnreadMarkField, kUnreadMarkValue);
}

bool is_unread(const v1::RefineStreamRequest& message) {
  const google::protobuf::UnknownFieldSet& unknown = message.GetReflection()->GetUnknownFields(message);
  return message.item_case() == v1::RefineStreamRequest::ITEM_NOT_SET && unknown.field_count() == 1 &&
         unknown.field(0).number() == kUnreadMarkField &&
         unknown.field(0).type() == google::protobuf::UnknownField::TYPE_VARINT &&
         unknown.field(0).varint() == kUnreadMarkValue;
}

grpc::Status resource_exhausted(std::size_t wanted, const WorkerPool& pool) {
  if (wanted > pool.queue_limit()) {
    // Can never fit, however long the client waits: no RetryInfo, so that clients split the
    // batch instead of retrying it.
    return frogger::server::resource_exhausted(
        std::to_string(wanted) + " candidates can never fit the work queue (at most " +
            std::to_string(pool.queue_limit()) + " queued): send at most " +
            std::to_string(pool.queue_limit()) + " per request",
        false);
  }
  return {grpc::StatusCode::RESOURCE_EXHAUSTED,
          "the work queue is full: " + std::to_string(wanted) + " candidate(s) do not fit (" +
              std::to_string(pool.queued()) + " of " + std::to_string(pool.queue_limit()) +
              " queued); retry later or send smaller batches"};
}

}  // namespace

struct GraspService::RequestLog {
  std::string request_id;
  std::string robot_id;
  std::string object_id;
  std::size_t candidates = 0;
};

struct GraspService::PreparedRequest {
  CachedRobot robot;
  CachedObject object;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  std::shared_ptr<const RefineSettings> settings;
  std::shared_ptr<const SimulationRequest> simulation;  ///< Evaluate's physics check, or null
  std::shared_ptr<const PictureRequest> picture;        ///< Render's picture, or null
};

GraspService::GraspService(ServiceContext context)
    : ctx_(std::move(context)) {
  if (ctx_.stream_window == 0) ctx_.stream_window = 4 * ctx_.pool->num_threads();
  if (!ctx_.renders) ctx_.renders = std::make_shared<ConcurrencyLimit>(1);
}

template <typename Body>
grpc::Status GraspService::handle(const char* method, grpc::ServerContext* context, Body&& body) {
  const auto start = Clock::now();
  active_calls_.fetch_add(1);
  struct Leave {
    std::atomic<std::size_t>& calls;
    ~Leave() { calls.fetch_sub(1); }
  } leave{active_calls_};
  RequestLog log;
  const auto& metadata = context->client_metadata();
  if (auto it = metadata.find("x-request-id"); it != metadata.end() && it->second.size() <= 64) {
    log.request_id.assign(it->second.data(), it->second.size());
  } else {
    log.request_id = std::to_string(next_request_id_.fetch_add(1));
  }
  context->AddInitialMetadata("x-request-id", log.request_id);

  // The bearer token was checked by the transport before this call reached a handler
  // (BearerAuthProcessor, see bearer_auth.hpp).
  grpc::Status status;
  try {
    if (refusing_new_calls_) {
      status = grpc::Status(grpc::StatusCode::UNAVAILABLE,
                            "the server is shutting down: send the call to another replica");
    } else {
      status = body(log);
    }
  } catch (const RpcError& error) {
    status = error.status;
  } catch (const InputError& error) {
    status = invalid_argument(error.what());
  } catch (const std::exception& error) {
    status = grpc::Status(grpc::StatusCode::INTERNAL, std::string("internal error: ") + error.what());
  }
  // A call gRPC cancelled is recorded as what happened, whatever the handler made of it (a
  // failed write, a stop it noticed first): DEADLINE_EXCEEDED when its deadline has passed,
  // else CANCELLED (the client cancelled or went away), never UNAVAILABLE or OK.
  if (context->IsCancelled()) {
    const bool deadline_passed = context->deadline() <= std::chrono::system_clock::now();
    const grpc::StatusCode code = status.error_code();
    if (deadline_passed && (status.ok() || code == grpc::StatusCode::UNAVAILABLE ||
                            code == grpc::StatusCode::CANCELLED)) {
      status = grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED, "the deadline passed");
    } else if (!deadline_passed && (status.ok() || code == grpc::StatusCode::UNAVAILABLE)) {
      status = grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client");
    }
  }
  // Messages echo client strings (names, paths); a status travels in trailers, which gRPC
  // limits to a few KiB, so a longer one would reach the client as RESOURCE_EXHAUSTED.
  if (constexpr std::size_t kMaxMessage = 2048; status.error_message().size() > kMaxMessage) {
    status = grpc::Status(status.error_code(),
                          status.error_message().substr(0, kMaxMessage) + "... (truncated)");
  }
  // google.rpc.BadRequest / RetryInfo in grpc-status-details-bin (message text unchanged).
  status = with_error_details(status);
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const std::string code = status_code_name(status.error_code());
  ctx_.metrics->record_request(method, code, seconds);
  const auto level = status.ok() ? spdlog::level::info
                     : status.error_code() == grpc::StatusCode::INTERNAL ? spdlog::level::err
                                                                         : spdlog::level::warn;
  ctx_.logger->log(level, "request={} method={} robot={} object={} candidates={} status={} "
                          "time={:.3f}s{}{}",
                   log.request_id, method, log.robot_id.empty() ? "-" : log.robot_id,
                   log.object_id.empty() ? "-" : log.object_id, log.candidates, code, seconds,
                   status.ok() ? "" : " message=", status.error_message());
  return status;
}

GraspService::PreparedRequest GraspService::prepare(const std::string& robot_id,
                                                    const std::string& object_id,
                                                    const v1::Pose* object_pose,
                                                    const v1::RefineOptions& options,
                                                    grpc::ServerContext* context,
                                                    RequestLog& log) {
  (void)context;
  require_model_id(robot_id, "robot_id");
  require_model_id(object_id, "object_id");
  log.robot_id = robot_id;
  log.object_id = object_id;
  PreparedRequest prepared;
  auto robot = ctx_.registry->find_robot(robot_id);
  if (!robot) {
    throw RpcError({grpc::StatusCode::NOT_FOUND,
                    "robot_id '" + robot_id + "': no such robot on this server (register it)"});
  }
  auto object = ctx_.registry->find_object(object_id);
  if (!object) {
    throw RpcError({grpc::StatusCode::NOT_FOUND,
                    "object_id '" + object_id + "': no such object on this server (register it)"});
  }
  prepared.robot = std::move(*robot);
  prepared.object = std::move(*object);
  if (object_pose != nullptr) prepared.X_WO = to_isometry(*object_pose, "object_pose");
  prepared.settings = std::make_shared<const RefineSettings>(to_refine_settings(options, "options"));
  return prepared;
}

WorkerPool::Job GraspService::make_job(JobKind kind, std::shared_ptr<const CandidateJob> job,
                                       std::shared_ptr<StopSignal> stop,
                                       std::shared_ptr<OutcomeQueue> outcomes) const {
  return [kind, job = std::move(job), stop = std::move(stop), outcomes = std::move(outcomes),
          solver = ctx_.solver, metrics = ctx_.metrics]() noexcept {
    SolveOutcome outcome;
    if (stop->stop_requested()) {
      outcome.status = grpc::Status(grpc::StatusCode::CANCELLED,
                                    "skipped: the request was cancelled, timed out or failed");
    } else {
      const auto start = Clock::now();
      try {
        switch (kind) {
          case JobKind::kRefine: outcome = solver->refine(*job, *stop); break;
          case JobKind::kEvaluate: outcome = solver->evaluate(*job, *stop); break;
          case JobKind::kGenerateTrial: outcome = solver->generate_trial(*job, *stop); break;
        }
      } catch (const InputError& error) {
        outcome.status = invalid_argument(error.what());
      } catch (const CacheBudgetError& error) {
        // The scene or a workspace does not fit the memory budget next to what is in use.
        outcome.status = grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED, error.what());
      } catch (const std::exception& error) {
        outcome.status = grpc::Status(grpc::StatusCode::INTERNAL,
                                      std::string("solver failed: ") + error.what());
      } catch (...) {
        outcome.status = grpc::Status(grpc::StatusCode::INTERNAL, "solver failed");
      }
      outcome.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
      metrics->record_candidate(kind_name(static_cast<int>(kind)), outcome.wall_time_s);
    }
    outcome.result.set_candidate_index(job->index);
    // A failure is this candidate's outcome only: the others go on (fault isolation). The stop
    // signal is for cancellation and deadlines.
    outcomes->push(std::move(outcome));
  };
}

grpc::Status GraspService::run_batch(
    JobKind kind, grpc::ServerContext* context, const PreparedRequest& prepared,
    const google::protobuf::RepeatedPtrField<v1::Candidate>& candidates,
    const char* candidates_field, google::protobuf::RepeatedPtrField<v1::GraspResult>* results,
    std::vector<Picture>* pictures) {
  const std::size_t count = static_cast<std::size_t>(candidates.size());
  if (count == 0) return invalid_argument(std::string(candidates_field) + ": at least one is required");

  auto stop = std::make_shared<StopSignal>(steady_deadline(*context));
  auto outcomes = std::make_shared<OutcomeQueue>();
  std::vector<WorkerPool::Job> jobs;
  jobs.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    auto job = std::make_shared<CandidateJob>();
    job->robot = prepared.robot.model;
    job->object = prepared.object.model;
    job->X_WO = prepared.X_WO;
    job->settings = prepared.settings;
    job->configuration =
        to_configuration(*job->robot, candidates[static_cast<int>(i)],
                         std::string(candidates_field) + "[" + std::to_string(i) + "]");
    job->index = static_cast<std::uint32_t>(i);
    job->seed = candidate_seed(prepared.settings->seed, i);
    job->simulation = prepared.simulation;
    job->picture = prepared.picture;
    jobs.push_back(make_job(kind, std::move(job), stop, outcomes));
  }
  if (!ctx_.pool->try_submit(jobs)) return resource_exhausted(count, *ctx_.pool);

  if (pictures != nullptr) pictures->assign(count, Picture{});
  results->Clear();
  results->Reserve(static_cast<int>(count));
  for (std::size_t i = 0; i < count; ++i) results->Add();
  std::size_t skipped = 0;  // stopped by cancellation or the deadline: never answered as OK
  for (std::size_t received = 0; received < count;) {
    if (context->IsCancelled()) {
      stop->request_stop();  // queued jobs are skipped, running solvers see stop_requested()
      return {grpc::StatusCode::CANCELLED, "cancelled by the client or its deadline"};
    }
    if (Clock::now() >= stop->deadline()) {
      stop->request_stop();
      return {grpc::StatusCode::DEADLINE_EXCEEDED, "the deadline passed before every candidate "
                                                   "was done (" + std::to_string(received) +
                                                   " of " + std::to_string(count) + ")"};
    }
    std::optional<SolveOutcome> outcome = outcomes->pop_for(kPollInterval);
    if (!outcome) continue;
    ++received;
    const std::uint32_t index = outcome->result.candidate_index();
    if (!outcome->status.ok()) {
      // Skipped because the request is being cancelled or ran out of time: the checks above
      // answer for the request on the next turn.
      if (outcome->status.error_code() == grpc::StatusCode::CANCELLED && stop->stop_requested()) {
        ++skipped;
        continue;
      }
      if (outcome->status.error_code() == grpc::StatusCode::UNIMPLEMENTED ||
          outcome->status.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
        // The server lacks what every candidate needs (the engine, or memory for the scene the
        // candidates share): the request's answer.
        stop->request_stop();
        return outcome->status;
      }
      set_candidate_error(results->Mutable(static_cast<int>(index)), index, outcome->status,
                          candidates_field);
      continue;
    }
    outcome->result.set_solve_time(outcome->result.solve_time() > 0.0 ? outcome->result.solve_time()
                                                                       : outcome->wall_time_s);
    results->Mutable(static_cast<int>(index))->Swap(&outcome->result);
    if (pictures != nullptr) (*pictures)[index] = std::move(outcome->picture);
  }
  if (skipped > 0) {
    if (context->IsCancelled()) return {grpc::StatusCode::CANCELLED, "cancelled by the client or its deadline"};
    return {grpc::StatusCode::DEADLINE_EXCEEDED,
            "the deadline passed before every candidate was done (" +
                std::to_string(count - skipped) + " of " + std::to_string(count) + ")"};
  }
  return grpc::Status::OK;
}

grpc::Status GraspService::RegisterRobot(grpc::ServerContext* context,
                                         const v1::RegisterRobotRequest* request,
                                         v1::RegisterRobotResponse* response) {
  return handle("RegisterRobot", context, [&](RequestLog& log) {
    if (context->IsCancelled()) return cancelled_before_build();
    const RobotSource source = to_robot_source(*request);
    std::optional<Registration<CachedRobot>> registered;
    try {
      registered = ctx_.registry->register_robot(source, registration_cancelled(context));
    } catch (const CacheBudgetError& error) {
      return resource_exhausted(error.what(), error.retryable());
    } catch (const RegistrationCancelled& error) {
      return grpc::Status(grpc::StatusCode::CANCELLED, error.what());  // DEADLINE_EXCEEDED: handle()
    }
    const Registration<CachedRobot>& registration = *registered;
    log.robot_id = registration.entry.id;
    response->set_robot_id(registration.entry.id);
    response->set_already_registered(registration.already_registered);
    fill_robot_info(registration.entry, response->mutable_robot());
    return grpc::Status::OK;
  });
}

grpc::Status GraspService::RegisterObject(grpc::ServerContext* context,
                                          const v1::RegisterObjectRequest* request,
                                          v1::RegisterObjectResponse* response) {
  return handle("RegisterObject", context, [&](RequestLog& log) {
    if (context->IsCancelled()) return cancelled_before_build();
    const ObjectSource source = to_object_source(*request);
    std::optional<Registration<CachedObject>> registered;
    try {
      registered = ctx_.registry->register_object(source, registration_cancelled(context));
    } catch (const CacheBudgetError& error) {
      return resource_exhausted(error.what(), error.retryable());
    } catch (const RegistrationCancelled& error) {
      return grpc::Status(grpc::StatusCode::CANCELLED, error.what());  // DEADLINE_EXCEEDED: handle()
    }
    const Registration<CachedObject>& registration = *registered;
    log.object_id = registration.entry.id;
    response->set_object_id(registration.entry.id);
    response->set_already_registered(registration.already_registered);
    fill_object_info(registration.entry, response->mutable_object());
    return grpc::Status::OK;
  });
}

grpc::Status GraspService::GetRobot(grpc::ServerContext* context,
                                    const v1::GetRobotRequest* request, v1::RobotInfo* response) {
  return handle("GetRobot", context, [&](RequestLog& log) {
    require_model_id(request->robot_id(), "robot_id");
    log.robot_id = request->robot_id();
    auto robot = ctx_.registry->find_robot(request->robot_id());
    if (!robot) {
      return grpc::Status(grpc::StatusCode::NOT_FOUND,
                          "robot_id '" + request->robot_id() + "': no such robot on this server");
    }
    fill_robot_info(*robot, response);
    return grpc::Status::OK;
  });
}

grpc::Status GraspService::GetObject(grpc::ServerContext* context,
                                     const v1::GetObjectRequest* request,
                                     v1::ObjectInfo* response) {
  return handle("GetObject", context, [&](RequestLog& log) {
    require_model_id(request->object_id(), "object_id");
    log.object_id = request->object_id();
    auto object = ctx_.registry->find_object(request->object_id());
    if (!object) {
      return grpc::Status(grpc::StatusCode::NOT_FOUND, "object_id '" + request->object_id() +
                                                           "': no such object on this server");
    }
    fill_object_info(*object, response);
    return grpc::Status::OK;
  });
}

grpc::Status GraspService::ListModels(grpc::ServerContext* context, const v1::ListModelsRequest*,
                                      v1::ListModelsResponse* response) {
  return handle("ListModels", context, [&](RequestLog&) {
    for (const CachedRobot& robot : ctx_.registry->robots()) {
      fill_robot_info(robot, response->add_robots());
    }
    for (const CachedObject& object : ctx_.registry->objects()) {
      fill_object_info(object, response->add_objects());
    }
    response->set_cache_bytes(ctx_.registry->stats().evictable_bytes);
    response->set_cache_budget_bytes(ctx_.registry->budget_bytes());
    return grpc::Status::OK;
  });
}

grpc::Status GraspService::Refine(grpc::ServerContext* context, const v1::RefineRequest* request,
                                  v1::RefineResponse* response) {
  return handle("Refine", context, [&](RequestLog& log) {
    log.candidates = static_cast<std::size_t>(request->candidates_size());
    const PreparedRequest prepared =
        prepare(request->robot_id(), request->object_id(),
                request->has_object_pose() ? &request->object_pose() : nullptr,
                request->options(), context, log);
    return run_batch(JobKind::kRefine, context, prepared, request->candidates(), "candidates",
                     response->mutable_results());
  });
}

grpc::Status GraspService::Evaluate(grpc::ServerContext* context,
                                    const v1::EvaluateRequest* request,
                                    v1::EvaluateResponse* response) {
  return handle("Evaluate", context, [&](RequestLog& log) {
    log.candidates = static_cast<std::size_t>(request->grasps_size());
    PreparedRequest prepared =
        prepare(request->robot_id(), request->object_id(),
                request->has_object_pose() ? &request->object_pose() : nullptr,
                request->options(), context, log);
    if (request->has_simulation()) {
      if (!GraspSimulator::available()) {
        return grpc::Status(grpc::StatusCode::UNIMPLEMENTED,
                            "simulation: this server was built without MuJoCo (no physics check)");
      }
      GraspSimulator::check_options(request->simulation(), "simulation");
      auto simulation = std::make_shared<SimulationRequest>();
      simulation->options = request->simulation();
      simulation->object_id = prepared.object.id;
      simulation->object_pieces = prepared.object.convex_pieces;
      prepared.simulation = std::move(simulation);
    }
    return run_batch(JobKind::kEvaluate, context, prepared, request->grasps(), "grasps",
                     response->mutable_results());
  });
}

namespace {

// A RenderRequest size option: unset takes `fallback`; set values must be in [lo, hi].
int picture_size(bool set, std::uint32_t value, int fallback, std::uint32_t lo, std::uint32_t hi,
                 const char* field) {
  if (!set) return fallback;
  require(value >= lo && value <= hi, std::string(field) + ": must be in [" + std::to_string(lo) + ", " +
                                          std::to_string(hi) + "] (got " + std::to_string(value) + ")");
  return static_cast<int>(value);
}

}  // namespace

grpc::Status GraspService::Render(grpc::ServerContext* context, const v1::RenderRequest* request,
                                  v1::RenderResponse* response) {
  return handle("Render", context, [&](RequestLog& log) {
    log.candidates = 1;
    PreparedRequest prepared =
        prepare(request->robot_id(), request->object_id(),
                request->has_object_pose() ? &request->object_pose() : nullptr,
                request->options(), context, log);
    // Bounded so that one request cannot occupy a worker for long or build a huge image: at
    // most 4 views of 1024 × 1024 (a default picture, 2 × 2 views of 480 × 360, takes well under
    // a second of software rendering).
    auto picture = std::make_shared<PictureRequest>();
    picture->view_width = picture_size(request->has_view_width(), request->view_width(), 480, 16, 1024, "view_width");
    picture->view_height =
        picture_size(request->has_view_height(), request->view_height(), 360, 16, 1024, "view_height");
    picture->columns = picture_size(request->has_columns(), request->columns(), 2, 1, 4, "columns");
    picture->squeezed = request->squeezed();
    require(request->has_grasp(), "grasp: required (the configuration to draw)");
    // Named "grasp" (not "grasp[0]") before the batch machinery sees it.
    (void)to_configuration(*prepared.robot.model, request->grasp(), "grasp");
    // Checked after the input, so that a client's mistakes read the same on every build.
    if (!GraspSimulator::can_render()) {
      return grpc::Status(grpc::StatusCode::UNIMPLEMENTED,
                          "render: this server was built without MuJoCo and OSMesa offscreen rendering "
                          "(no pictures); `frogger render` draws a saved grasp where they are installed");
    }
    // Drawn one at a time (one GL context): a render beyond the limit is refused at once rather
    // than holding a worker that waits for the context.
    const std::optional<ConcurrencyLimit::Permit> permit = ctx_.renders->try_acquire();
    if (!permit) {
      return frogger::server::resource_exhausted(
          "render: " + std::to_string(ctx_.renders->limit()) +
              " picture(s) already being drawn (frogger-server --max-renders " +
              std::to_string(ctx_.renders->limit()) + "); retry later",
          true);
    }
    auto simulation = std::make_shared<SimulationRequest>();  // default options: the squeeze's
    simulation->object_id = prepared.object.id;
    simulation->object_pieces = prepared.object.convex_pieces;
    prepared.simulation = std::move(simulation);
    prepared.picture = std::move(picture);

    google::protobuf::RepeatedPtrField<v1::Candidate> grasps;
    *grasps.Add() = request->grasp();
    google::protobuf::RepeatedPtrField<v1::GraspResult> results;
    std::vector<Picture> pictures;
    const grpc::Status status = run_batch(JobKind::kEvaluate, context, prepared, grasps, "grasp", &results, &pictures);
    if (!status.ok()) return status;
    v1::GraspResult& result = *results.Mutable(0);
    if (result.has_error()) {
      return grpc::Status(static_cast<grpc::StatusCode>(result.error().code()), result.error().message());
    }
    Picture& drawn = pictures.at(0);
    if (drawn.png.empty()) return grpc::Status(grpc::StatusCode::INTERNAL, "render: the solver drew no picture");
    response->set_png(std::move(drawn.png));
    response->set_width(drawn.width);
    response->set_height(drawn.height);
    response->mutable_grasp()->Swap(&result);
    return grpc::Status::OK;
  });
}

grpc::Status GraspService::RefineStream(
    grpc::ServerContext* context,
    grpc::ServerReaderWriter<v1::RefineStreamResponse, v1::RefineStreamRequest>* stream) {
  return handle("RefineStream", context, [&](RequestLog& log) {
    v1::RefineStreamRequest message;
    mark_unread(message);
    if (!stream->Read(&message)) {
      if (!is_unread(message)) {
        return invalid_argument("setup: the first message of the RefineStream is not a valid protobuf "
                                "RefineStreamRequest (it did not parse)");
      }
      return grpc::Status::OK;  // the client sent nothing
    }
    if (message.item_case() != v1::RefineStreamRequest::kSetup) {
      return invalid_argument("setup: the first message of a RefineStream must be the setup");
    }
    const v1::RefineSetup& setup = message.setup();
    const PreparedRequest prepared =
        prepare(setup.robot_id(), setup.object_id(),
                setup.has_object_pose() ? &setup.object_pose() : nullptr, setup.options(),
                context, log);

    auto stop = std::make_shared<StopSignal>(steady_deadline(*context));
    auto outcomes = std::make_shared<OutcomeQueue>();
    // In-band answers that never reach the pool (bad candidate, full queue).
    std::mutex direct_mutex;
    std::vector<v1::RefineStreamResponse> direct_answers;
    std::counting_semaphore<> window(static_cast<std::ptrdiff_t>(ctx_.stream_window));
    std::atomic<std::size_t> expected{0};
    std::atomic<bool> reading_done{false};
    std::atomic<bool> write_failed{false};

    // The writer: answers in completion order while this thread keeps reading. Nothing may
    // escape a thread function (std::terminate): a failure ends the stream as a failed write.
    std::atomic<bool> writer_failed{false};
    std::thread writer([&]() noexcept {
     try {
      std::size_t written = 0;
      for (;;) {
        std::vector<v1::RefineStreamResponse> answers;
        {
          std::lock_guard lock(direct_mutex);
          answers.swap(direct_answers);
        }
        if (std::optional<SolveOutcome> outcome = outcomes->pop_for(kPollInterval)) {
          v1::RefineStreamResponse& answer = answers.emplace_back();
          answer.set_candidate_index(outcome->result.candidate_index());
          if (outcome->status.ok()) {
            if (outcome->result.solve_time() <= 0.0) {
              outcome->result.set_solve_time(outcome->wall_time_s);
            }
            answer.mutable_result()->Swap(&outcome->result);
          } else {
            answer.mutable_error()->set_code(static_cast<int>(outcome->status.error_code()));
            answer.mutable_error()->set_message(outcome->status.error_message());
          }
        }
        for (v1::RefineStreamResponse& answer : answers) {
          if (!write_failed && !stream->Write(answer)) write_failed = true;
          ++written;
          window.release();
        }
        if (reading_done && written == expected) return;
        if (context->IsCancelled() || write_failed) {
          stop->request_stop();
          if (reading_done) return;
        }
      }
     } catch (...) {
      writer_failed = true;
      write_failed = true;
      stop->request_stop();  // the reader sees write_failed at its next poll
     }
    });
    // Joins the writer however this scope is left (an exception past a joinable std::thread
    // would terminate the process).
    struct JoinWriter {
      std::thread& thread;
      std::atomic<bool>& done;
      StopSignal& stop;
      ~JoinWriter() {
        if (std::uncaught_exceptions() > 0) stop.request_stop();
        done = true;
        if (thread.joinable()) thread.join();
      }
    } join_writer{writer, reading_done, *stop};

    std::size_t index = 0;
    while (!context->IsCancelled() && !write_failed) {
      // Backpressure: read no further ahead than the window of unanswered candidates.
      while (!window.try_acquire_for(kPollInterval)) {
        if (context->IsCancelled() || write_failed) break;
      }
      if (context->IsCancelled() || write_failed) break;
      mark_unread(message);
      const bool read = stream->Read(&message);
      // A failed Read is the end of the stream, or a message that is not valid protobuf.
      const bool unparseable = !read && !is_unread(message);
      if (!read && !unparseable) {
        window.release();
        break;
      }
      const std::uint32_t candidate_index = static_cast<std::uint32_t>(index++);
      log.candidates = index;
      ++expected;
      v1::RefineStreamResponse direct;
      direct.set_candidate_index(candidate_index);
      try {
        if (unparseable) {
          // Fault isolation, as for any bad candidate: this message's answer is the error and
          // the stream reads on (the transport delivered the next message intact).
          ctx_.logger->warn("request={} method=RefineStream message {} is not valid protobuf",
                            log.request_id, candidate_index);
          throw InputError("candidate: not a valid protobuf RefineStreamRequest message (it did not parse)");
        }
        if (message.item_case() != v1::RefineStreamRequest::kCandidate) {
          throw InputError("candidate: expected a candidate message (the setup comes only once)");
        }
        auto job = std::make_shared<CandidateJob>();
        job->robot = prepared.robot.model;
        job->object = prepared.object.model;
        job->X_WO = prepared.X_WO;
        job->settings = prepared.settings;
        job->configuration = to_configuration(*job->robot, message.candidate(), "candidate");
        job->index = candidate_index;
        job->seed = candidate_seed(prepared.settings->seed, candidate_index);
        if (ctx_.pool->try_submit(make_job(JobKind::kRefine, std::move(job), stop, outcomes))) {
          continue;
        }
        const grpc::Status full = resource_exhausted(1, *ctx_.pool);
        direct.mutable_error()->set_code(static_cast<int>(full.error_code()));
        direct.mutable_error()->set_message(full.error_message());
      } catch (const InputError& error) {
        direct.mutable_error()->set_code(static_cast<int>(grpc::StatusCode::INVALID_ARGUMENT));
        direct.mutable_error()->set_message(error.what());
      } catch (const std::exception& error) {
        direct.mutable_error()->set_code(static_cast<int>(grpc::StatusCode::INTERNAL));
        direct.mutable_error()->set_message(std::string("candidate: internal error: ") + error.what());
      }
      std::lock_guard lock(direct_mutex);
      direct_answers.push_back(std::move(direct));
    }
    reading_done = true;
    writer.join();
    if (writer_failed) {
      return grpc::Status(grpc::StatusCode::INTERNAL, "the stream's writer failed");
    }
    if (context->IsCancelled()) {
      return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client or its deadline");
    }
    if (write_failed) return grpc::Status(grpc::StatusCode::CANCELLED, "the client went away");
    return grpc::Status::OK;
  });
}

grpc::Status GraspService::Generate(grpc::ServerContext* context,
                                    const v1::GenerateRequest* request,
                                    grpc::ServerWriter<v1::GenerateResponse>* writer) {
  return handle("Generate", context, [&](RequestLog& log) {
    const PreparedRequest prepared =
        prepare(request->robot_id(), request->object_id(),
                request->has_object_pose() ? &request->object_pose() : nullptr,
                request->options(), context, log);
    require(request->num_grasps() >= 1, "num_grasps: must be at least 1");
    double time_limit_s = 60.0;
    // Range-checked before it becomes a time point: 1e10 s in nanoseconds overflows the clock.
    if (request->has_time_limit()) time_limit_s = to_duration_seconds(request->time_limit(), "time_limit");
    // Trials stop at the earlier of the client's deadline and the time limit.
    auto stop = std::make_shared<StopSignal>(std::min(steady_after(time_limit_s), steady_deadline(*context)));
    auto outcomes = std::make_shared<OutcomeQueue>();
    const std::size_t parallel = ctx_.pool->num_threads();
    std::uint32_t next_trial = 0;
    std::size_t in_flight = 0;
    std::uint32_t found = 0;
    // A failed trial is dropped and the others go on; a run of failures with no success between
    // them (the same fault in every trial) ends the request with the first failure's status.
    std::optional<grpc::Status> first_failure;
    std::size_t failures_in_a_row = 0;
    const std::size_t max_failures_in_a_row = std::max<std::size_t>(8, 2 * parallel);
    auto submit_trials = [&] {
      while (in_flight < parallel && !stop->stop_requested()) {
        auto job = std::make_shared<CandidateJob>();
        job->robot = prepared.robot.model;
        job->object = prepared.object.model;
        job->X_WO = prepared.X_WO;
        job->settings = prepared.settings;
        job->configuration.joint_positions = prepared.robot.model->nominal_q().tail(
            prepared.robot.model->nq() - prepared.robot.model->num_base_coordinates());
        job->index = next_trial;
        job->seed = candidate_seed(prepared.settings->seed, next_trial);
        if (!ctx_.pool->try_submit(make_job(JobKind::kGenerateTrial, std::move(job), stop,
                                            outcomes))) {
          if (in_flight == 0) throw RpcError(resource_exhausted(1, *ctx_.pool));
          return;  // the queue is busy: refill when a trial finishes
        }
        ++next_trial;
        ++in_flight;
      }
    };
    submit_trials();
    while (in_flight > 0) {
      // Running trials poll the stop flag, not the clock: raise it at the time limit too.
      if (context->IsCancelled() || Clock::now() >= stop->deadline()) stop->request_stop();
      std::optional<SolveOutcome> outcome = outcomes->pop_for(kPollInterval);
      if (!outcome) continue;
      --in_flight;
      log.candidates = next_trial;
      if (outcome->status.error_code() == grpc::StatusCode::CANCELLED && stop->stop_requested()) {
        continue;  // skipped after the limit
      }
      if (!outcome->status.ok()) {
        const grpc::Status failure(outcome->status.error_code(),
                                   "trial " + std::to_string(outcome->result.candidate_index()) +
                                       ": " + outcome->status.error_message());
        ctx_.logger->warn("request={} method=Generate {}", log.request_id, failure.error_message());
        if (!first_failure) first_failure = failure;
        if (failure.error_code() == grpc::StatusCode::UNIMPLEMENTED ||
            ++failures_in_a_row >= max_failures_in_a_row) {
          stop->request_stop();  // running trials hold their own references and wind down
          return *first_failure;
        }
        submit_trials();
        continue;
      }
      failures_in_a_row = 0;
      if (outcome->result.feasible() && found < request->num_grasps()) {
        v1::GenerateResponse response;
        response.set_solves(outcome->solves);
        response.set_trial_time(outcome->wall_time_s);
        response.mutable_result()->Swap(&outcome->result);
        if (!writer->Write(response)) {
          stop->request_stop();
          return grpc::Status(grpc::StatusCode::CANCELLED, "the client went away");
        }
        if (++found == request->num_grasps()) stop->request_stop();
      }
      submit_trials();
    }
    if (context->IsCancelled()) {
      return grpc::Status(grpc::StatusCode::CANCELLED, "cancelled by the client or its deadline");
    }
    // Never OK and empty because of a fault: with no grasp found, a trial's failure is the answer.
    if (found == 0 && first_failure) return *first_failure;
    return grpc::Status::OK;  // num_grasps found, or the time limit passed (count the results)
  });
}

}  // namespace frogger::server
