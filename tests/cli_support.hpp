// Running the reefsph program from a test: its exit code and its output.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace reefsph::testing {

struct Result {
  int code;
  std::string output;  // stdout and stderr
};

/// A shell command line, with stderr joined to stdout.
inline Result run_command(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// REEFSPH_BINARY with `args` (shell words), under `env` (VAR=value ...).
inline Result run_env(const std::string& env, const std::string& args) {
  return run_command((env.empty() ? "" : "env " + env + " ") + std::string(REEFSPH_BINARY) + " " + args);
}

inline Result run(const std::string& args) { return run_env("", args); }

/// REEFSPH_BINARY with `args` after the shell words `prefix` (e.g.
/// "ulimit -f 100; exec"), in sh.
inline Result run_shell(const std::string& prefix, const std::string& args) {
  return run_command("sh -c '" + prefix + " \"$0\" \"$@\"' " + std::string(REEFSPH_BINARY) + " " + args);
}

/// A new empty folder for one test.
inline std::filesystem::path temp_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("reefsph_cli_" + name + "_" + std::to_string(getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace reefsph::testing
