// Fault isolation in the service (issue 12): a candidate whose solve throws is that candidate's
// result and nothing else's — in Refine, Evaluate, RefineStream and Generate — and no exception
// reaches std::terminate. In-process server with a solver that fails on marked candidates.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <vector>

#include "common/error.hpp"
#include "server_test_support.hpp"

namespace frogger::server {
namespace {

namespace v1 = frogger::v1;
using testing::EchoSolver;
using testing::TestServer;
using testing::test_config;

constexpr double kPoison = 0.777;  // the first joint's value that makes the solver throw

// Echoes, but throws on candidates whose first joint is kPoison, and on Generate trials whose
// index is listed (or every trial when `all_trials_fail`).
class FaultySolver : public EchoSolver {
 public:
  explicit FaultySolver(std::vector<std::uint32_t> failing_trials = {}, bool all_trials_fail = false)
      : failing_trials_(std::move(failing_trials)), all_trials_fail_(all_trials_fail) {}

  SolveOutcome refine(const CandidateJob& job, const StopSignal& stop) override {
    if (job.configuration.joint_positions.size() > 0 && job.configuration.joint_positions[0] == kPoison) {
      throw std::runtime_error("injected solver fault");
    }
    return EchoSolver::refine(job, stop);
  }
  SolveOutcome evaluate(const CandidateJob& job, const StopSignal& stop) override {
    if (job.configuration.joint_positions.size() > 0 && job.configuration.joint_positions[0] == kPoison) {
      throw InputError("injected engine refusal");
    }
    return EchoSolver::evaluate(job, stop);
  }
  SolveOutcome generate_trial(const CandidateJob& job, const StopSignal& stop) override {
    if (all_trials_fail_ ||
        std::find(failing_trials_.begin(), failing_trials_.end(), job.index) != failing_trials_.end()) {
      throw std::runtime_error("injected trial fault");
    }
    return EchoSolver::generate_trial(job, stop);
  }

 private:
  std::vector<std::uint32_t> failing_trials_;
  bool all_trials_fail_;
};

v1::Candidate candidate(double first_joint) {
  v1::Candidate c;
  for (int i = 0; i < 22; ++i) c.mutable_q()->add_values(i < 6 ? 0.0 : 0.1 + 0.001 * i);
  c.mutable_q()->set_values(6, first_joint);
  return c;
}

TEST(FaultIsolation, RefineAndEvaluateReportAFailedCandidateInItsOwnResult) {
  auto solver = std::make_shared<FaultySolver>();
  TestServer t(test_config(), solver);
  const std::string robot = t.register_allegro();
  const std::string object = t.register_sphere(0.05);
  v1::RefineRequest request;
  request.set_robot_id(robot);
  request.set_object_id(object);
  for (const double first : {0.1, kPoison, 0.2, 0.3}) *request.add_candidates() = candidate(first);
  v1::RefineResponse response;
  grpc::ClientContext c1;
  const grpc::Status status = t.stub->Refine(&c1, request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  ASSERT_EQ(response.results_size(), 4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(response.results(i).candidate_index(), static_cast<std::uint32_t>(i));
    if (i == 1) {
      ASSERT_TRUE(response.results(i).has_error());
      EXPECT_EQ(response.results(i).error().code(), static_cast<int>(grpc::StatusCode::INTERNAL));
      EXPECT_NE(response.results(i).error().message().find("candidates[1]"), std::string::npos);
      EXPECT_NE(response.results(i).error().message().find("injected solver fault"), std::string::npos);
      EXPECT_EQ(response.results(i).q_size(), 0);
    } else {
      EXPECT_FALSE(response.results(i).has_error()) << i;
      ASSERT_EQ(response.results(i).q_size(), 22) << i;
      EXPECT_DOUBLE_EQ(response.results(i).q(6), request.candidates(i).q().values(6));
    }
  }

  v1::EvaluateRequest evaluate;
  evaluate.set_robot_id(robot);
  evaluate.set_object_id(object);
  for (const double first : {kPoison, 0.2}) *evaluate.add_grasps() = candidate(first);
  v1::EvaluateResponse evaluated;
  grpc::ClientContext c2;
  ASSERT_TRUE(t.stub->Evaluate(&c2, evaluate, &evaluated).ok());
  ASSERT_EQ(evaluated.results_size(), 2);
  EXPECT_EQ(evaluated.results(0).error().code(), static_cast<int>(grpc::StatusCode::INVALID_ARGUMENT));
  EXPECT_NE(evaluated.results(0).error().message().find("grasps[0]: injected engine refusal"), std::string::npos)
      << evaluated.results(0).error().message();
  EXPECT_FALSE(evaluated.results(1).has_error());
  EXPECT_EQ(evaluated.results(1).q_size(), 22);
}

TEST(FaultIsolation, AFailedStreamCandidateDoesNotCancelTheOthers) {
  auto solver = std::make_shared<FaultySolver>();
  TestServer t(test_config(), solver);
  const std::string robot = t.register_allegro();
  const std::string object = t.register_sphere(0.05);
  grpc::ClientContext context;
  auto stream = t.stub->RefineStream(&context);
  v1::RefineStreamRequest setup;
  setup.mutable_setup()->set_robot_id(robot);
  setup.mutable_setup()->set_object_id(object);
  ASSERT_TRUE(stream->Write(setup));
  constexpr int kCount = 12;
  for (int i = 0; i < kCount; ++i) {
    v1::RefineStreamRequest message;
    *message.mutable_candidate() = candidate(i == 3 || i == 7 ? kPoison : 0.1 + 0.01 * i);
    ASSERT_TRUE(stream->Write(message));
  }
  stream->WritesDone();
  std::vector<int> kind(kCount, -1);  // 1 result, 0 error
  v1::RefineStreamResponse answer;
  while (stream->Read(&answer)) {
    ASSERT_LT(answer.candidate_index(), static_cast<std::uint32_t>(kCount));
    EXPECT_EQ(kind[answer.candidate_index()], -1) << "answered twice";
    kind[answer.candidate_index()] = answer.has_result() ? 1 : 0;
    if (answer.has_error()) {
      EXPECT_NE(answer.error().message().find("injected solver fault"), std::string::npos)
          << answer.candidate_index() << ": " << answer.error().message();
    }
  }
  ASSERT_TRUE(stream->Finish().ok());
  for (int i = 0; i < kCount; ++i) EXPECT_EQ(kind[i], i == 3 || i == 7 ? 0 : 1) << i;
}

TEST(FaultIsolation, GenerateDropsAFailedTrialAndNeverAnswersOkAndEmptyBecauseOfFaults) {
  {
    // Trial 0 (would be feasible) throws; trials 2 and 4 give the two grasps.
    TestServer t(test_config(), std::make_shared<FaultySolver>(std::vector<std::uint32_t>{0}));
    v1::GenerateRequest request;
    request.set_robot_id(t.register_allegro());
    request.set_object_id(t.register_sphere(0.05));
    request.set_num_grasps(2);
    request.set_time_limit(30.0);
    grpc::ClientContext context;
    auto reader = t.stub->Generate(&context, request);
    v1::GenerateResponse response;
    int grasps = 0;
    while (reader->Read(&response)) {
      EXPECT_NE(response.result().candidate_index(), 0u);
      ++grasps;
    }
    EXPECT_TRUE(reader->Finish().ok());
    EXPECT_EQ(grasps, 2);
  }
  {
    // Every trial throws: the fault is the answer, not OK with nothing.
    TestServer t(test_config(), std::make_shared<FaultySolver>(std::vector<std::uint32_t>{}, true));
    v1::GenerateRequest request;
    request.set_robot_id(t.register_allegro());
    request.set_object_id(t.register_sphere(0.05));
    request.set_num_grasps(1);
    request.set_time_limit(30.0);
    grpc::ClientContext context;
    auto reader = t.stub->Generate(&context, request);
    v1::GenerateResponse response;
    while (reader->Read(&response)) {
    }
    const grpc::Status status = reader->Finish();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INTERNAL) << status.error_message();
    EXPECT_NE(status.error_message().find("injected trial fault"), std::string::npos);
  }
}

}  // namespace
}  // namespace frogger::server
