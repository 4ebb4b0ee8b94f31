#pragma once
// Options every remote subcommand shares: where the server is and how to authenticate.

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include <CLI/CLI.hpp>

#include "frogger/client/client.hpp"

namespace frogger::cli {

struct RemoteConnection {
  std::string server;  ///< HOST:PORT
  std::string token;   ///< bearer token; empty: $FROGGER_AUTH_TOKEN when set
  double connect_timeout_s = 5.0;
  double call_timeout_s = 0.0;  ///< 0: no deadline
};

/// Adds --server (required unless `server_optional`), --token, --connect-timeout and --timeout
/// to `command`.
void add_remote_options(CLI::App& command, RemoteConnection& connection, bool server_optional = false);

ClientOptions client_options(const RemoteConnection& connection);

/// Runs a remote subcommand's `body` (returning its exit status) and reports what it throws:
/// a server error (ClientError) on stderr with exit status 1, bad input (InputError) with 2.
int remote_exit_status(const std::string& command, const std::function<int()>& body);

/// Writes `document` to `path` when one was given (--json), saying so on stdout.
void write_json_if_asked(const nlohmann::json& document, const std::string& path);

}  // namespace frogger::cli
