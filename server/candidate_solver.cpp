#include "candidate_solver.hpp"

#include <string>

namespace frogger::server {

namespace {
SolveOutcome unavailable(const std::string& what) {
  SolveOutcome outcome;
  outcome.status = grpc::Status(
      grpc::StatusCode::UNIMPLEMENTED,
      what + " is not available in this build: the refiner (engine) is not integrated yet. "
             "Model registration and queries work; the request itself was valid.");
  return outcome;
}
}  // namespace

SolveOutcome UnavailableSolver::refine(const CandidateJob&, const StopSignal&) {
  return unavailable("Refine");
}
SolveOutcome UnavailableSolver::evaluate(const CandidateJob&, const StopSignal&) {
  return unavailable("Evaluate");
}
SolveOutcome UnavailableSolver::generate_trial(const CandidateJob&, const StopSignal&) {
  return unavailable("Generate");
}

}  // namespace frogger::server
