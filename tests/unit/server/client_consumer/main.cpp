// Compiles and links against the installed frogger_client package; run without a server it
// reports the connection failure as a ClientError (exit 0 when that is what happened).
#include <chrono>
#include <iostream>

#include <frogger/client/client.hpp>

int main() {
  frogger::ClientOptions options;
  options.target = "127.0.0.1:1";  // nothing listens on port 1
  options.connect_timeout = std::chrono::milliseconds(200);
  try {
    frogger::Client client(options);
  } catch (const frogger::ClientError& error) {
    std::cout << "expected: " << error.what() << "\n";
    return error.code() == grpc::StatusCode::UNAVAILABLE ? 0 : 1;
  }
  return 1;
}
