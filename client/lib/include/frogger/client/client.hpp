#pragma once
// frogger::Client: the C++ client of the frogger grasp server (API: frogger/v1/frogger.proto,
// installed with this package under share/frogger/proto).
//
//   frogger::Client client({.target = "127.0.0.1:50051"});
//   const std::string object = client.register_object_file("mug.obj");
//   frogger::v1::RefineRequest request;                 // robot_id, object_id, options, candidates
//   std::vector<frogger::v1::GraspResult> results = client.refine(request);
//
// Models are remembered once registered: when a call answers NOT_FOUND for a robot or object
// this client registered (a restarted or fresh replica has an empty cache), the client
// registers it again — on every replica when the target names several (a replica list, or a
// dns: name resolved now), since a load-balanced registration could miss the replica that
// lacks it — and retries the call once. Ids are content hashes, so they do not change.
// Every failure throws ClientError (status code + the server's message).
//
// Thread-safe: one Client may be used by many threads at once (calls share one channel).

#include <array>
#include <chrono>
#include <cstddef>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <grpcpp/channel.h>
#include <grpcpp/security/credentials.h>
#include <grpcpp/support/channel_arguments.h>

#include "frogger/client/client_error.hpp"
#include "frogger/v1/frogger.grpc.pb.h"

namespace frogger {

namespace client_detail {
struct ReplicaAddress;
}

struct ClientOptions {
  /// Where the server is: HOST:PORT, any gRPC target URI (e.g. dns:///frogger-headless:50051 for
  /// the replicas behind a Kubernetes headless Service), or a comma-separated list of IP:PORT
  /// replicas (becomes gRPC's static ipv4:/ipv6: resolver target).
  std::string target = "127.0.0.1:50051";
  /// Load balancing over every address the target resolves to: "round_robin" (each call goes to
  /// the next replica), "pick_first", or empty for automatic: round_robin for a replica list and
  /// for resolver URIs (dns:///…, which may resolve to many replicas), pick_first for a single
  /// HOST:PORT (which reconnects at once when its server comes back).
  std::string load_balancing;
  /// Attempts per call for UNAVAILABLE (gRPC's transparent retry policy, 1 to 5; 1 = no retry).
  /// A call that already started on a replica that then dies is not retried by gRPC itself:
  /// refine_chunked() re-sends such chunks.
  int max_attempts = 3;
  /// The constructor waits this long for the channel to be ready (ClientError UNAVAILABLE).
  std::chrono::milliseconds connect_timeout{5000};
  /// Deadline of each call (0: none). Refinement calls can take long: size it to the batch.
  std::chrono::milliseconds call_timeout{0};
  std::string auth_token;  ///< sent as "authorization: Bearer <token>" when not empty
  bool tls = false;        ///< TLS with the system roots, or `root_certificates_pem` when set
  std::string root_certificates_pem;
  int max_message_mb = 256;  ///< send and receive limit (batches of meshes can be large)
};

/// How refine_chunked() spreads a batch over replicas.
struct ChunkOptions {
  std::size_t chunk_size = 16;      ///< candidates per Refine RPC (≥ 1)
  std::size_t max_concurrent = 4;   ///< RPCs in flight at once (≥ 1)
  /// Sends of one chunk while it fails with UNAVAILABLE, RESOURCE_EXHAUSTED, ABORTED or NOT_FOUND
  /// (a replica without the model: it is registered again before each send).
  int max_attempts = 8;
};

/// One answer of refine_stream(): the candidate's index (its position in the input) and its
/// result or its in-band error.
using StreamCallback = std::function<void(const v1::RefineStreamResponse&)>;

/// The input of refine_stream(): fills `candidate` with the next candidate and returns true, or
/// returns false when there are no more. Called on the stream's writer thread, only as far
/// ahead as the window of unanswered candidates allows (so a sampler runs lazily).
using CandidateSource = std::function<bool(v1::Candidate& candidate)>;

class Client {
 public:
  /// Connects to options.target and waits until the channel is ready.
  explicit Client(ClientOptions options);

  /// Standard gRPC health check (grpc.health.v1.Health/Check) of `service` ("" = the server):
  /// true when SERVING. Throws ClientError when the call itself fails.
  bool healthy(const std::string& service = "");

  // Registration. Each returns the model's id and remembers the request for re-registration.
  std::string register_robot(const v1::RegisterRobotRequest& request);
  /// URDF and hand spec files; every <mesh filename="..."> of the URDF is read relative to the
  /// URDF's directory (a "package://<name>/" prefix is dropped first).
  std::string register_robot_files(const std::string& urdf_path, const std::string& hand_spec_path);
  std::string register_object(const v1::RegisterObjectRequest& request,
                              v1::ObjectInfo* info = nullptr);
  /// Mesh bytes; `format` the extension without dot ("obj"), `scale` to metres.
  std::string register_object_bytes(std::string bytes, const std::string& format,
                                    double scale = 1.0, v1::ObjectInfo* info = nullptr);
  /// A mesh file; the format is its extension.
  std::string register_object_file(const std::string& path, double scale = 1.0,
                                   v1::ObjectInfo* info = nullptr);

  /// A point cloud in the object frame: `points` x, y, z per point (m), `normals` empty or
  /// nx, ny, nz per point, `viewpoints` the camera positions (m; may be empty). The server
  /// reconstructs a closed surface (ObjectReport.point_cloud says how well it fits).
  std::string register_point_cloud(const std::vector<double>& points, const std::vector<double>& normals = {},
                                   const std::vector<std::array<double, 3>>& viewpoints = {},
                                   const v1::ReconstructionOptions& options = {}, v1::ObjectInfo* info = nullptr);
  /// A .ply or .xyz file (see point_cloud_file.hpp), coordinates times `scale` to metres.
  std::string register_point_cloud_file(const std::string& path, double scale = 1.0,
                                        const std::vector<std::array<double, 3>>& viewpoints = {},
                                        const v1::ReconstructionOptions& options = {}, v1::ObjectInfo* info = nullptr);

  v1::RobotInfo get_robot(const std::string& robot_id);
  v1::ObjectInfo get_object(const std::string& object_id);
  v1::ListModelsResponse list_models();

  /// One result per candidate, in order.
  std::vector<v1::GraspResult> refine(const v1::RefineRequest& request);
  /// refine() for large batches on many replicas: the candidates are split into chunks of
  /// `chunk_size`, each one Refine RPC (so round_robin spreads them), at most `max_concurrent`
  /// in flight; a chunk whose RPC fails for a transient reason (the replica died, its queue was
  /// full, it had not seen the model) is sent again, to whichever replica the channel picks. One result per candidate, in
  /// order, candidate_index global. Results equal refine() of each chunk's own request: the
  /// per-candidate seeds follow the index within the chunk.
  std::vector<v1::GraspResult> refine_chunked(const v1::RefineRequest& request, const ChunkOptions& chunks);

  /// refine() on a background thread.
  std::future<std::vector<v1::GraspResult>> refine_async(v1::RefineRequest request);

  /// Streams `candidates` with at most `max_in_flight` unanswered at once and calls `on_answer`
  /// (on the calling thread) for each answer as it arrives (any order; see candidate_index).
  /// Returns when every candidate is answered; throws ClientError if the stream ends early.
  /// An exception thrown by `on_answer` cancels the stream and propagates to the caller
  /// unchanged (after the stream's threads are wound down).
  void refine_stream(const v1::RefineSetup& setup, const std::vector<v1::Candidate>& candidates,
                     std::size_t max_in_flight, const StreamCallback& on_answer);
  /// The same with candidates drawn from `next_candidate` until it returns false. An exception
  /// it throws cancels the stream and is rethrown to the caller unchanged (never
  /// std::terminate), after the answers already received were passed to `on_answer`.
  void refine_stream(const v1::RefineSetup& setup, const CandidateSource& next_candidate,
                     std::size_t max_in_flight, const StreamCallback& on_answer);

  /// Server-side sampling + refinement: calls `on_grasp` for each feasible grasp as it arrives
  /// and returns them all.
  std::vector<v1::GenerateResponse> generate(
      const v1::GenerateRequest& request,
      const std::function<void(const v1::GenerateResponse&)>& on_grasp = {});

  /// Metrics and violations of given grasps, no refinement.
  std::vector<v1::GraspResult> evaluate(const v1::EvaluateRequest& request);

  /// A picture of one grasp (RenderResponse: PNG bytes, the image size, the grasp's evaluation),
  /// the views `frogger render` draws. ClientError UNIMPLEMENTED from a server built without
  /// MuJoCo and OSMesa.
  v1::RenderResponse render(const v1::RenderRequest& request);

  const std::shared_ptr<grpc::Channel>& channel() const { return channel_; }

 private:
  std::unique_ptr<grpc::ClientContext> make_context() const;
  /// Re-registers the remembered models among (robot_id, object_id) — on every replica the
  /// target names when it names several, else through the channel; false if none is known.
  bool reregister(const std::string& robot_id, const std::string& object_id);
  /// A pick_first channel to one replica (cached).
  std::shared_ptr<grpc::Channel> replica_channel(const client_detail::ReplicaAddress& replica);
  /// Runs `call` and, on NOT_FOUND for a model this client knows, re-registers and retries once.
  template <typename Call>
  grpc::Status with_reregistration(const std::string& robot_id, const std::string& object_id,
                                   Call&& call);

  ClientOptions options_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::GraspService::Stub> stub_;
  std::mutex known_mutex_;
  std::map<std::string, v1::RegisterRobotRequest> known_robots_;
  std::map<std::string, v1::RegisterObjectRequest> known_objects_;
  std::shared_ptr<grpc::ChannelCredentials> credentials_;
  grpc::ChannelArguments replica_arguments_;
  std::mutex replica_mutex_;
  std::map<std::string, std::shared_ptr<grpc::Channel>> replica_channels_;
};

}  // namespace frogger
