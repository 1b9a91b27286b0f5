// The corpus of broken configurations: each tests/bad_configs/NAME.yaml is checked by the real CLI, run from that
// folder, and must exit 2 with exactly the stderr in NAME.expected. NAME.args, if present, adds arguments.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include <unistd.h>

#include <catch2/catch.hpp>

#include "support/test_support.hpp"

namespace {

std::string readText(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

}  // namespace

TEST_CASE("every broken configuration of the corpus gives exactly its expected messages", "[config][cli]") {
  const std::filesystem::path folder = rmpkit::test::sourcePath("tests/bad_configs");
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() >= 30);
  for (const auto& file : files) {
    const std::filesystem::path expected_file = std::filesystem::path(file).replace_extension(".expected");
    const std::filesystem::path args_file = std::filesystem::path(file).replace_extension(".args");
    INFO(file.filename().string());
    REQUIRE(std::filesystem::exists(expected_file));
    std::string args;
    if (std::filesystem::exists(args_file)) {
      args = readText(args_file);
      while (!args.empty() && (args.back() == '\n' || args.back() == ' ')) args.pop_back();
    }
    const std::string stderr_file = "/tmp/rmpkit_bad_config_" + std::to_string(::getpid()) + ".txt";
    const std::string command = "cd '" + folder.string() + "' && " + RMPKIT_CLI + " check " + file.filename().string() +
                                (args.empty() ? "" : " " + args) + " >/dev/null 2>" + stderr_file;
    const int status = std::system(command.c_str());
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 2);
    CHECK(readText(stderr_file) == readText(expected_file));
    std::remove(stderr_file.c_str());
  }
}
