#include "frogger/client/client.hpp"
#include "frogger/client/point_cloud_file.hpp"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <semaphore>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <tinyxml2.h>

#include "channel_config.hpp"
#include "health_probe.hpp"

namespace frogger {

namespace {

// The filename attribute of every <mesh> element of a URDF, in document order, read with
// tinyxml2: comments, CDATA, either quote and entities are what XML says they are (a text scan
// took a commented-out <mesh> for a reference to upload).
std::vector<std::string> urdf_mesh_filenames(const std::string& urdf, const std::string& source) {
  tinyxml2::XMLDocument document;
  if (document.Parse(urdf.data(), urdf.size()) != tinyxml2::XML_SUCCESS) {
    throw ClientError("read " + source,
                      grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                                   std::string("the URDF is not well-formed XML: ") + document.ErrorStr()));
  }
  std::vector<std::string> filenames;
  std::vector<const tinyxml2::XMLElement*> pending;  // depth first, without recursion
  if (document.RootElement() != nullptr) pending.push_back(document.RootElement());
  while (!pending.empty()) {
    const tinyxml2::XMLElement* element = pending.back();
    pending.pop_back();
    if (std::strcmp(element->Name(), "mesh") == 0) {
      if (const char* filename = element->Attribute("filename"); filename != nullptr && *filename != '\0') {
        filenames.emplace_back(filename);
      }
    }
    // Children pushed last-first, so that they are visited in document order.
    std::vector<const tinyxml2::XMLElement*> children;
    for (const tinyxml2::XMLElement* child = element->FirstChildElement(); child != nullptr;
         child = child->NextSiblingElement()) {
      children.push_back(child);
    }
    pending.insert(pending.end(), children.rbegin(), children.rend());
  }
  return filenames;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ClientError("read " + path.string(),
                      grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "cannot open the file"));
  }
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

void throw_unless_ok(const char* rpc, const grpc::Status& status) {
  if (!status.ok()) throw ClientError(rpc, status);
}

}  // namespace

Client::Client(ClientOptions options) : options_(std::move(options)) {
  grpc::ChannelArguments arguments;
  const int limit = options_.max_message_mb * 1024 * 1024;
  arguments.SetMaxReceiveMessageSize(limit);
  arguments.SetMaxSendMessageSize(limit);
  std::shared_ptr<grpc::ChannelCredentials> credentials;
  if (options_.tls) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = options_.root_certificates_pem;
    credentials = grpc::SslCredentials(ssl);
  } else {
    credentials = grpc::InsecureChannelCredentials();
  }
  if (!options_.load_balancing.empty() && options_.load_balancing != "round_robin" &&
      options_.load_balancing != "pick_first") {
    throw ClientError("connect " + options_.target,
                      grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                                   "ClientOptions.load_balancing must be round_robin, pick_first or empty, got '" +
                                       options_.load_balancing + "'"));
  }
  if (options_.max_attempts < 1 || options_.max_attempts > 5) {
    throw ClientError("connect " + options_.target,
                      grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                                   "ClientOptions.max_attempts must be in [1, 5], got " +
                                       std::to_string(options_.max_attempts)));
  }
  const std::string policy = !options_.load_balancing.empty() ? options_.load_balancing
                             : client_detail::spans_replicas(options_.target) ? "round_robin"
                                                                                : "pick_first";
  arguments.SetServiceConfigJSON(client_detail::service_config_json(policy, options_.max_attempts));
  // A replica that restarts is found again within ~0.1–2 s (gRPC's default backoff starts at 1 s
  // and grows to 120 s).
  arguments.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 100);
  arguments.SetInt(GRPC_ARG_MIN_RECONNECT_BACKOFF_MS, 100);
  arguments.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 2000);
  std::string target;
  try {
    target = client_detail::resolver_target(options_.target);
  } catch (const std::invalid_argument& error) {
    throw ClientError("connect " + options_.target, grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, error.what()));
  }
  credentials_ = credentials;
  replica_arguments_ = arguments;
  replica_arguments_.SetServiceConfigJSON(client_detail::service_config_json("pick_first", options_.max_attempts));
  channel_ = grpc::CreateCustomChannel(target, credentials, arguments);
  const auto deadline = std::chrono::system_clock::now() + options_.connect_timeout;
  if (!channel_->WaitForConnected(deadline)) {
    throw ClientError("connect " + options_.target,
                      grpc::Status(grpc::StatusCode::UNAVAILABLE,
                                   "no connection within " +
                                       std::to_string(options_.connect_timeout.count()) + " ms"));
  }
  stub_ = v1::GraspService::NewStub(channel_);
}

std::unique_ptr<grpc::ClientContext> Client::make_context() const {
  auto context = std::make_unique<grpc::ClientContext>();
  if (options_.call_timeout.count() > 0) {
    context->set_deadline(std::chrono::system_clock::now() + options_.call_timeout);
  }
  if (!options_.auth_token.empty()) {
    context->AddMetadata("authorization", "Bearer " + options_.auth_token);
  }
  return context;
}

bool Client::healthy(const std::string& service) {
  auto context = make_context();
  return client_detail::check_health(channel_, *context, service) == 1;  // SERVING
}

std::string Client::register_robot(const v1::RegisterRobotRequest& request) {
  v1::RegisterRobotResponse response;
  auto context = make_context();
  throw_unless_ok("RegisterRobot", stub_->RegisterRobot(context.get(), request, &response));
  std::lock_guard lock(known_mutex_);
  known_robots_.insert_or_assign(response.robot_id(), request);
  return response.robot_id();
}

std::string Client::register_robot_files(const std::string& urdf_path,
                                         const std::string& hand_spec_path) {
  v1::RegisterRobotRequest request;
  request.set_urdf(read_file(urdf_path));
  request.set_hand_spec(read_file(hand_spec_path));
  const std::filesystem::path directory = std::filesystem::path(urdf_path).parent_path();
  std::set<std::string> seen;
  for (const std::string& filename : urdf_mesh_filenames(request.urdf(), urdf_path)) {
    if (!seen.insert(filename).second) continue;
    std::string relative = filename;
    if (relative.starts_with("package://")) {
      const std::size_t slash = relative.find('/', std::string("package://").size());
      relative = slash == std::string::npos ? std::string() : relative.substr(slash + 1);
    } else if (relative.starts_with("file://")) {
      relative = relative.substr(std::string("file://").size());
    }
    v1::MeshFile* mesh = request.add_meshes();
    mesh->set_filename(filename);
    const std::filesystem::path path(relative);
    mesh->set_data(read_file(path.is_absolute() ? path : directory / path));
  }
  return register_robot(request);
}

std::string Client::register_object(const v1::RegisterObjectRequest& request, v1::ObjectInfo* info) {
  v1::RegisterObjectResponse response;
  auto context = make_context();
  throw_unless_ok("RegisterObject", stub_->RegisterObject(context.get(), request, &response));
  if (info != nullptr) *info = response.object();
  std::lock_guard lock(known_mutex_);
  known_objects_.insert_or_assign(response.object_id(), request);
  return response.object_id();
}

std::string Client::register_object_bytes(std::string bytes, const std::string& format, double scale,
                                          v1::ObjectInfo* info) {
  v1::RegisterObjectRequest request;
  request.mutable_mesh()->set_data(std::move(bytes));
  request.mutable_mesh()->set_format(format);
  if (scale != 1.0) request.mutable_mesh()->set_scale(scale);
  return register_object(request, info);
}

std::string Client::register_object_file(const std::string& path, double scale, v1::ObjectInfo* info) {
  std::string extension = std::filesystem::path(path).extension().string();
  if (!extension.empty()) extension.erase(0, 1);
  return register_object_bytes(read_file(path), extension, scale, info);
}

std::string Client::register_point_cloud(const std::vector<double>& points, const std::vector<double>& normals,
                                         const std::vector<std::array<double, 3>>& viewpoints,
                                         const v1::ReconstructionOptions& options, v1::ObjectInfo* info) {
  v1::RegisterObjectRequest request;
  v1::PointCloudSource* cloud = request.mutable_point_cloud();
  cloud->mutable_points()->Add(points.begin(), points.end());
  cloud->mutable_normals()->Add(normals.begin(), normals.end());
  for (const auto& v : viewpoints) {
    v1::Vector3* out = cloud->add_viewpoints();
    out->set_x(v[0]);
    out->set_y(v[1]);
    out->set_z(v[2]);
  }
  *cloud->mutable_options() = options;
  return register_object(request, info);
}

std::string Client::register_point_cloud_file(const std::string& path, double scale,
                                              const std::vector<std::array<double, 3>>& viewpoints,
                                              const v1::ReconstructionOptions& options, v1::ObjectInfo* info) {
  PointCloudData data;
  try {
    data = read_point_cloud_file(path, scale);
  } catch (const PointCloudFileError& error) {
    throw ClientError("read " + path, grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, error.what()));
  }
  return register_point_cloud(data.points, data.normals, viewpoints, options, info);
}

std::shared_ptr<grpc::Channel> Client::replica_channel(const client_detail::ReplicaAddress& replica) {
  std::lock_guard lock(replica_mutex_);
  if (auto it = replica_channels_.find(replica.target); it != replica_channels_.end()) return it->second;
  // Replicas come and go (pods are rescheduled): the cache forgets them all past a bound.
  constexpr std::size_t kMaxReplicaChannels = 256;
  if (replica_channels_.size() >= kMaxReplicaChannels) replica_channels_.clear();
  grpc::ChannelArguments arguments = replica_arguments_;
  // The certificate names the service's host, not the replica's IP.
  if (options_.tls && !replica.host_name.empty()) {
    arguments.SetSslTargetNameOverride(replica.host_name);
  }
  auto channel = grpc::CreateCustomChannel(replica.target, credentials_, arguments);
  replica_channels_.emplace(replica.target, channel);
  return channel;
}

bool Client::reregister(const std::string& robot_id, const std::string& object_id) {
  std::optional<v1::RegisterRobotRequest> robot;
  std::optional<v1::RegisterObjectRequest> object;
  {
    std::lock_guard lock(known_mutex_);
    if (auto it = known_robots_.find(robot_id); it != known_robots_.end()) robot = it->second;
    if (auto it = known_objects_.find(object_id); it != known_objects_.end()) object = it->second;
  }
  if (!robot && !object) return false;
  const std::vector<client_detail::ReplicaAddress> replicas = client_detail::replica_addresses(options_.target);
  if (replicas.size() <= 1) {
    if (robot) register_robot(*robot);
    if (object) register_object(*object);
    return true;
  }
  // Through the load-balanced channel the registration would reach some replica, not
  // necessarily the one that answered NOT_FOUND (and with round_robin the retry a third one).
  // So the models go to every replica, a few at a time; a replica that is down is skipped, and
  // the registration fails only if no replica took it.
  auto register_on = [&](const client_detail::ReplicaAddress& replica) -> std::pair<const char*, grpc::Status> {
    const auto stub = v1::GraspService::NewStub(replica_channel(replica));
    if (robot) {
      v1::RegisterRobotResponse response;
      auto context = make_context();
      grpc::Status status = stub->RegisterRobot(context.get(), *robot, &response);
      if (!status.ok()) return {"RegisterRobot", status};
    }
    if (object) {
      v1::RegisterObjectResponse response;
      auto context = make_context();
      grpc::Status status = stub->RegisterObject(context.get(), *object, &response);
      if (!status.ok()) return {"RegisterObject", status};
    }
    return {"", grpc::Status::OK};
  };
  constexpr std::size_t kConcurrentRegistrations = 8;
  bool registered = false;
  std::optional<std::pair<const char*, grpc::Status>> first_failure;
  for (std::size_t begin = 0; begin < replicas.size(); begin += kConcurrentRegistrations) {
    std::vector<std::future<std::pair<const char*, grpc::Status>>> sends;
    for (std::size_t i = begin; i < std::min(replicas.size(), begin + kConcurrentRegistrations); ++i) {
      sends.push_back(std::async(std::launch::async, register_on, replicas[i]));
    }
    for (auto& send : sends) {
      auto [rpc, status] = send.get();
      if (status.ok()) {
        registered = true;
      } else if (!first_failure) {
        first_failure.emplace(rpc, status);
      }
    }
  }
  if (!registered && first_failure) throw ClientError(first_failure->first, first_failure->second);
  return true;
}

template <typename Call>
grpc::Status Client::with_reregistration(const std::string& robot_id, const std::string& object_id,
                                         Call&& call) {
  grpc::Status status = call();
  if (status.error_code() == grpc::StatusCode::NOT_FOUND && reregister(robot_id, object_id)) {
    status = call();
  }
  return status;
}

v1::RobotInfo Client::get_robot(const std::string& robot_id) {
  v1::GetRobotRequest request;
  request.set_robot_id(robot_id);
  v1::RobotInfo info;
  throw_unless_ok("GetRobot", with_reregistration(robot_id, "", [&] {
                    auto context = make_context();
                    return stub_->GetRobot(context.get(), request, &info);
                  }));
  return info;
}

v1::ObjectInfo Client::get_object(const std::string& object_id) {
  v1::GetObjectRequest request;
  request.set_object_id(object_id);
  v1::ObjectInfo info;
  throw_unless_ok("GetObject", with_reregistration("", object_id, [&] {
                    auto context = make_context();
                    return stub_->GetObject(context.get(), request, &info);
                  }));
  return info;
}

v1::ListModelsResponse Client::list_models() {
  v1::ListModelsResponse response;
  auto context = make_context();
  throw_unless_ok("ListModels", stub_->ListModels(context.get(), v1::ListModelsRequest(), &response));
  return response;
}

std::vector<v1::GraspResult> Client::refine(const v1::RefineRequest& request) {
  v1::RefineResponse response;
  throw_unless_ok("Refine", with_reregistration(request.robot_id(), request.object_id(), [&] {
                    response.Clear();
                    auto context = make_context();
                    return stub_->Refine(context.get(), request, &response);
                  }));
  return {std::make_move_iterator(response.mutable_results()->begin()),
          std::make_move_iterator(response.mutable_results()->end())};
}

std::vector<v1::GraspResult> Client::refine_chunked(const v1::RefineRequest& request, const ChunkOptions& chunks) {
  if (chunks.chunk_size == 0 || chunks.max_concurrent == 0 || chunks.max_attempts < 1) {
    throw ClientError("Refine", grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                                             "ChunkOptions: chunk_size, max_concurrent and max_attempts must be >= 1"));
  }
  const std::size_t n = static_cast<std::size_t>(request.candidates_size());
  std::vector<v1::GraspResult> results(n);
  std::mutex mutex;
  std::size_t next_chunk_start = 0;
  std::exception_ptr first_error;
  // Workers pull chunk starts; each chunk is sent until it succeeds or fails for good.
  auto worker = [&] {
    for (;;) {
      std::size_t start = 0;
      {
        const std::lock_guard<std::mutex> lock(mutex);
        if (first_error || next_chunk_start >= n) return;
        start = next_chunk_start;
        next_chunk_start += chunks.chunk_size;
      }
      const std::size_t end = std::min(n, start + chunks.chunk_size);
      v1::RefineRequest chunk = request;
      chunk.clear_candidates();
      for (std::size_t i = start; i < end; ++i) *chunk.add_candidates() = request.candidates(static_cast<int>(i));
      try {
        std::vector<v1::GraspResult> answered;
        for (int attempt = 1;; ++attempt) {
          try {
            answered = refine(chunk);
            break;
          } catch (const ClientError& error) {
            const grpc::StatusCode code = error.code();
            // NOT_FOUND even after refine() registered the model on every replica: a replica
            // restarted in between (or one the client cannot enumerate); the next send tries again.
            const bool transient = code == grpc::StatusCode::UNAVAILABLE ||
                                   code == grpc::StatusCode::RESOURCE_EXHAUSTED ||
                                   code == grpc::StatusCode::ABORTED || code == grpc::StatusCode::NOT_FOUND;
            if (!transient || attempt >= chunks.max_attempts) throw;
            std::this_thread::sleep_for(std::chrono::milliseconds(50 * attempt));
          }
        }
        for (v1::GraspResult& result : answered) {
          const std::size_t global = start + result.candidate_index();
          result.set_candidate_index(static_cast<std::uint32_t>(global));
          results[global] = std::move(result);
        }
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!first_error) first_error = std::current_exception();
        return;
      }
    }
  };
  const std::size_t num_chunks = (n + chunks.chunk_size - 1) / chunks.chunk_size;
  std::vector<std::thread> threads;
  for (std::size_t t = 1; t < std::min(chunks.max_concurrent, num_chunks); ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& thread : threads) thread.join();
  if (first_error) std::rethrow_exception(first_error);
  return results;
}

std::future<std::vector<v1::GraspResult>> Client::refine_async(v1::RefineRequest request) {
  return std::async(std::launch::async,
                    [this, request = std::move(request)] { return refine(request); });
}

void Client::refine_stream(const v1::RefineSetup& setup, const std::vector<v1::Candidate>& candidates,
                           std::size_t max_in_flight, const StreamCallback& on_answer) {
  std::size_t next = 0;
  refine_stream(
      setup,
      [&](v1::Candidate& candidate) {
        if (next == candidates.size()) return false;
        candidate = candidates[next++];
        return true;
      },
      max_in_flight, on_answer);
}

void Client::refine_stream(const v1::RefineSetup& setup, const CandidateSource& next_candidate,
                           std::size_t max_in_flight, const StreamCallback& on_answer) {
  if (max_in_flight == 0) max_in_flight = 1;
  std::size_t answered = 0;
  // Exceptions from the caller's source (writer thread) and callback (this thread) are the
  // caller's: the stream is cancelled and wound down (no thread may be left joinable, no
  // exception may cross a thread unmanaged), then the first one is rethrown.
  std::exception_ptr callback_error;
  std::exception_ptr source_error;
  // Candidates sent before the first answer: sent again when a fresh replica refuses the setup.
  std::mutex taken_mutex;
  std::vector<v1::Candidate> taken;
  auto run = [&](std::vector<v1::Candidate> replay) -> grpc::Status {
    auto context = make_context();
    auto stream = stub_->RefineStream(context.get());
    v1::RefineStreamRequest first;
    *first.mutable_setup() = setup;
    if (!stream->Write(first)) return stream->Finish();
    // The writer keeps at most max_in_flight candidates unanswered; the reader (this thread)
    // frees a slot per answer.
    std::counting_semaphore<> slots(static_cast<std::ptrdiff_t>(max_in_flight));
    std::atomic<bool> stop_writing{false};
    std::atomic<std::size_t> written{0};
    std::atomic<bool> source_done{false};
    std::thread writer([&]() noexcept {
      try {
        v1::RefineStreamRequest message;
        std::size_t replayed = 0;
        while (true) {
          slots.acquire();
          if (stop_writing) break;
          v1::Candidate* candidate = message.mutable_candidate();
          if (replayed < replay.size()) {
            *candidate = std::move(replay[replayed++]);
          } else if (!next_candidate(*candidate)) {
            break;
          }
          {
            std::lock_guard lock(taken_mutex);
            if (answered == 0) taken.push_back(*candidate);
          }
          if (!stream->Write(message)) break;
          ++written;
        }
        source_done = true;
      } catch (...) {
        source_error = std::current_exception();
        context->TryCancel();  // the caller's source failed (or out of memory): end the call
      }
      stream->WritesDone();
    });
    v1::RefineStreamResponse answer;
    while (stream->Read(&answer)) {
      {
        std::lock_guard lock(taken_mutex);
        ++answered;
        taken.clear();
      }
      slots.release();
      try {
        on_answer(answer);
      } catch (...) {
        callback_error = std::current_exception();
        context->TryCancel();
        break;
      }
    }
    stop_writing = true;
    slots.release(static_cast<std::ptrdiff_t>(max_in_flight) + 1);
    writer.join();
    while (stream->Read(&answer)) {
    }
    grpc::Status status = stream->Finish();
    if (status.ok() && (!source_done || answered < written)) {
      status = grpc::Status(grpc::StatusCode::INTERNAL,
                            "the stream ended after " + std::to_string(answered) + " of " +
                                std::to_string(written.load()) + " answers");
    }
    return status;
  };
  grpc::Status status = run({});
  if (callback_error) std::rethrow_exception(callback_error);
  if (source_error) std::rethrow_exception(source_error);
  // A fresh replica fails the setup before answering anything: register again and retry, with
  // the candidates already taken from the source sent again first.
  if (status.error_code() == grpc::StatusCode::NOT_FOUND && answered == 0 &&
      reregister(setup.robot_id(), setup.object_id())) {
    std::vector<v1::Candidate> replay;
    {
      std::lock_guard lock(taken_mutex);
      replay.swap(taken);
    }
    status = run(std::move(replay));
    if (callback_error) std::rethrow_exception(callback_error);
    if (source_error) std::rethrow_exception(source_error);
  }
  throw_unless_ok("RefineStream", status);
}

std::vector<v1::GenerateResponse> Client::generate(
    const v1::GenerateRequest& request, const std::function<void(const v1::GenerateResponse&)>& on_grasp) {
  std::vector<v1::GenerateResponse> grasps;
  auto run = [&]() -> grpc::Status {
    auto context = make_context();
    auto reader = stub_->Generate(context.get(), request);
    v1::GenerateResponse response;
    while (reader->Read(&response)) {
      if (on_grasp) on_grasp(response);
      grasps.push_back(response);
    }
    return reader->Finish();
  };
  grpc::Status status = run();
  if (status.error_code() == grpc::StatusCode::NOT_FOUND && grasps.empty() &&
      reregister(request.robot_id(), request.object_id())) {
    status = run();
  }
  throw_unless_ok("Generate", status);
  return grasps;
}

std::vector<v1::GraspResult> Client::evaluate(const v1::EvaluateRequest& request) {
  v1::EvaluateResponse response;
  throw_unless_ok("Evaluate", with_reregistration(request.robot_id(), request.object_id(), [&] {
                    response.Clear();
                    auto context = make_context();
                    return stub_->Evaluate(context.get(), request, &response);
                  }));
  return {std::make_move_iterator(response.mutable_results()->begin()),
          std::make_move_iterator(response.mutable_results()->end())};
}

v1::RenderResponse Client::render(const v1::RenderRequest& request) {
  v1::RenderResponse response;
  throw_unless_ok("Render", with_reregistration(request.robot_id(), request.object_id(), [&] {
                    response.Clear();
                    auto context = make_context();
                    return stub_->Render(context.get(), request, &response);
                  }));
  return response;
}

}  // namespace frogger
