#include "parse_error_interceptor.hpp"

#include <string>

#include "error_details.hpp"

namespace frogger::server {

namespace {

using grpc::experimental::InterceptionHookPoints;
using grpc::experimental::ServerRpcInfo;

class ParseErrorInterceptor final : public grpc::experimental::Interceptor {
 public:
  ParseErrorInterceptor(ServerRpcInfo* info, std::shared_ptr<std::atomic<std::uint64_t>> counter)
      : info_(info), counter_(std::move(counter)) {}

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::POST_RECV_MESSAGE) &&
        methods->GetRecvMessage() == nullptr) {
      parse_failed_ = true;
    }
    if (parse_failed_ &&
        methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS) &&
        methods->GetSendStatus().error_code() == grpc::StatusCode::INTERNAL) {
      counter_->fetch_add(1, std::memory_order_relaxed);
      methods->ModifySendStatus(with_error_details(grpc::Status(
          grpc::StatusCode::INVALID_ARGUMENT,
          std::string("request: not a valid protobuf message for ") + info_->method())));
    }
    methods->Proceed();
  }

 private:
  ServerRpcInfo* info_;
  std::shared_ptr<std::atomic<std::uint64_t>> counter_;
  bool parse_failed_ = false;
};

}  // namespace

grpc::experimental::Interceptor* ParseErrorInterceptorFactory::CreateServerInterceptor(
    ServerRpcInfo* info) {
  if (info->type() != ServerRpcInfo::Type::UNARY &&
      info->type() != ServerRpcInfo::Type::SERVER_STREAMING) {
    return nullptr;  // no interceptor for this call
  }
  return new ParseErrorInterceptor(info, unparseable_);
}

}  // namespace frogger::server
