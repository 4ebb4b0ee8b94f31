// status_code_name: abseil's canonical names for every gRPC status code, "UNKNOWN" beyond them.
#include <gtest/gtest.h>

#include "frogger/v1/status_code_name.h"

namespace frogger {
namespace {

TEST(StatusCodeName, EveryCanonicalCodeHasItsName) {
  const char* const expected[] = {"OK",        "CANCELLED",          "UNKNOWN",
                                  "INVALID_ARGUMENT", "DEADLINE_EXCEEDED", "NOT_FOUND",
                                  "ALREADY_EXISTS",   "PERMISSION_DENIED", "RESOURCE_EXHAUSTED",
                                  "FAILED_PRECONDITION", "ABORTED",       "OUT_OF_RANGE",
                                  "UNIMPLEMENTED",    "INTERNAL",          "UNAVAILABLE",
                                  "DATA_LOSS",        "UNAUTHENTICATED"};
  for (int code = 0; code <= 16; ++code) {
    EXPECT_EQ(status_code_name(static_cast<grpc::StatusCode>(code)), expected[code]) << code;
  }
  EXPECT_EQ(status_code_name(grpc::StatusCode::RESOURCE_EXHAUSTED), "RESOURCE_EXHAUSTED");
  EXPECT_EQ(status_code_name(static_cast<grpc::StatusCode>(99)), "UNKNOWN");
}

}  // namespace
}  // namespace frogger
