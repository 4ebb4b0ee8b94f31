// ServerConfig: defaults, JSON config file, environment and command-line precedence, validation.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <variant>
#include <vector>

#include "common/error.hpp"
#include "grasp_server.hpp"
#include "server_config.hpp"

namespace frogger::server {
namespace {

CommandLineResult parse(const std::vector<std::string>& args,
                        const std::optional<std::string>& env_token = std::nullopt) {
  std::vector<const char*> argv{"frogger-server"};
  for (const std::string& arg : args) argv.push_back(arg.c_str());
  return parse_command_line(static_cast<int>(argv.size()), argv.data(), env_token);
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ServerConfig, DefaultsBindLoopback) {
  const auto result = parse({});
  ASSERT_TRUE(std::holds_alternative<ServerConfig>(result));
  const auto& config = std::get<ServerConfig>(result);
  EXPECT_EQ(config.address, "127.0.0.1:50051");
  EXPECT_EQ(config.metrics_address, "127.0.0.1:9464");
  EXPECT_GE(config.threads, 1u);
  EXPECT_TRUE(config.auth_token.empty());
  EXPECT_TRUE(config.preload_builtins);
}

TEST(ServerConfig, CommandLineOverridesConfigFileWhichOverridesDefaults) {
  const std::string path = write_temp("frogger_config.json",
                                      R"({"threads": 3, "cache-mb": 64, "log-level": "debug",
                                          "metrics-address": "off", "preload-builtins": false})");
  const auto result = parse({"--config", path, "--threads", "5", "--queue-limit", "10"});
  ASSERT_TRUE(std::holds_alternative<ServerConfig>(result));
  const auto& config = std::get<ServerConfig>(result);
  EXPECT_EQ(config.threads, 5u);        // command line wins
  EXPECT_EQ(config.cache_mb, 64u);      // from the file
  EXPECT_EQ(config.log_level, "debug"); // from the file
  EXPECT_EQ(config.queue_limit, 10u);
  EXPECT_EQ(config.metrics_address, "off");
  EXPECT_FALSE(config.preload_builtins);
}

TEST(ServerConfig, AuthTokenFromEnvironmentUnlessGivenOnTheCommandLine) {
  auto from_env = parse({}, std::string("env-secret"));
  EXPECT_EQ(std::get<ServerConfig>(from_env).auth_token, "env-secret");
  auto from_cli = parse({"--auth-token", "cli-secret"}, std::string("env-secret"));
  EXPECT_EQ(std::get<ServerConfig>(from_cli).auth_token, "cli-secret");
}

TEST(ServerConfig, ServingSettingsHaveKubernetesDefaultsAndAreValidated) {
  const ServerConfig defaults = std::get<ServerConfig>(parse({}));
  EXPECT_EQ(defaults.drain_seconds, 5.0);
  EXPECT_EQ(defaults.drain_timeout_s, 20.0);
  EXPECT_EQ(defaults.max_renders, 1u);  // one GL context: pictures are drawn one at a time
  EXPECT_LT(defaults.drain_seconds + defaults.drain_timeout_s, 30.0);  // k8s default grace
  EXPECT_TRUE(defaults.metrics_token.empty());
  const ServerConfig given = std::get<ServerConfig>(
      parse({"--drain-seconds", "2.5", "--max-rpc-threads", "32", "--max-concurrent-streams", "8",
             "--metrics-token", "m", "--threads", "4", "--max-renders", "2"}));
  EXPECT_EQ(given.max_renders, 2u);
  EXPECT_EQ(given.drain_seconds, 2.5);
  EXPECT_EQ(given.max_rpc_threads, 32u);
  EXPECT_EQ(given.max_concurrent_streams, 8u);
  EXPECT_EQ(given.metrics_token, "m");
  const std::vector<const char*> argv{"frogger-server"};
  const auto from_env = parse_command_line(1, argv.data(), std::nullopt, std::string("env-m"));
  EXPECT_EQ(std::get<ServerConfig>(from_env).metrics_token, "env-m");
  for (const auto& [args, field] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--drain-seconds", "-1"}, "drain-seconds"},
           {{"--drain-seconds", "1e300"}, "drain-seconds"},
           {{"--max-rpc-threads", "2"}, "max-rpc-threads"},
           {{"--max-concurrent-streams", "0"}, "max-concurrent-streams"},
           {{"--max-renders", "0"}, "max-renders"},
           {{"--threads", "2", "--max-renders", "3"}, "max-renders"}}) {
    const auto result = parse(args);
    ASSERT_TRUE(std::holds_alternative<CommandLineExit>(result)) << args.front() << " " << args.back();
    EXPECT_EQ(std::get<CommandLineExit>(result).exit_code, 2);
    EXPECT_NE(std::get<CommandLineExit>(result).text.find(field), std::string::npos)
        << std::get<CommandLineExit>(result).text;
  }
}

TEST(ServerConfig, EveryInterfaceWithoutATokenIsWarnedAbout) {
  ServerConfig config = default_server_config();
  EXPECT_TRUE(exposure_warnings(config).empty());  // loopback
  for (const std::string address : {"0.0.0.0:50051", "[::]:50051"}) {
    config.address = address;
    config.auth_token.clear();
    const auto warnings = exposure_warnings(config);
    ASSERT_EQ(warnings.size(), 1u) << address;
    EXPECT_NE(warnings[0].find("without a bearer token"), std::string::npos);
    config.auth_token = "t";
    EXPECT_TRUE(exposure_warnings(config).empty()) << address;
  }
  config.metrics_address = "0.0.0.0:9464";
  ASSERT_EQ(exposure_warnings(config).size(), 1u);
  EXPECT_NE(exposure_warnings(config)[0].find("metrics"), std::string::npos);
  config.metrics_token = "m";
  EXPECT_TRUE(exposure_warnings(config).empty());
  config.metrics_address = "off";
  config.metrics_token.clear();
  EXPECT_TRUE(exposure_warnings(config).empty());
}

TEST(ServerConfig, HelpIsReadableAndExitsZero) {
  const auto result = parse({"--help"});
  ASSERT_TRUE(std::holds_alternative<CommandLineExit>(result));
  const auto& exit = std::get<CommandLineExit>(result);
  EXPECT_EQ(exit.exit_code, 0);
  for (const char* option : {"--address", "--threads", "--cache-mb", "--max-message-mb",
                             "--queue-limit", "--log-level", "--config", "--tls-cert", "--tls-key",
                             "--auth-token", "--metrics-address"}) {
    EXPECT_NE(exit.text.find(option), std::string::npos) << option;
  }
}

TEST(ServerConfig, BadValuesExitWithAMessageNamingTheSetting) {
  auto unknown_flag = parse({"--no-such-flag"});
  ASSERT_TRUE(std::holds_alternative<CommandLineExit>(unknown_flag));
  EXPECT_NE(std::get<CommandLineExit>(unknown_flag).exit_code, 0);

  auto zero_threads = parse({"--threads", "0"});
  ASSERT_TRUE(std::holds_alternative<CommandLineExit>(zero_threads));
  EXPECT_NE(std::get<CommandLineExit>(zero_threads).text.find("threads"), std::string::npos);

  auto half_tls = parse({"--tls-cert", "cert.pem"});
  ASSERT_TRUE(std::holds_alternative<CommandLineExit>(half_tls));
  EXPECT_NE(std::get<CommandLineExit>(half_tls).text.find("tls-key"), std::string::npos);

  auto no_port = parse({"--address", "localhost"});
  ASSERT_TRUE(std::holds_alternative<CommandLineExit>(no_port));
  EXPECT_NE(std::get<CommandLineExit>(no_port).text.find("address"), std::string::npos);
}

TEST(ServerConfig, JsonErrorsNameTheKey) {
  ServerConfig config = default_server_config();
  try {
    apply_config_json(R"({"thread": 2})", "cfg.json", config);
    FAIL() << "unknown key accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("\"thread\""), std::string::npos);
  }
  try {
    apply_config_json(R"({"threads": "two"})", "cfg.json", config);
    FAIL() << "wrong type accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("threads"), std::string::npos);
  }
  EXPECT_THROW(apply_config_json("{not json", "cfg.json", config), InputError);
  EXPECT_THROW(apply_config_json("[1]", "cfg.json", config), InputError);
}

TEST(ServerConfig, SplitsHostAndPort) {
  EXPECT_EQ(split_host_port("127.0.0.1:0", "a").port, 0);
  EXPECT_EQ(split_host_port("[::1]:50051", "a").host, "::1");
  EXPECT_THROW(split_host_port("host:99999", "a"), InputError);
  EXPECT_THROW(split_host_port(":80", "a"), InputError);
}

}  // namespace
}  // namespace frogger::server
