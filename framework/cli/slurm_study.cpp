// `rmpkit study FILE --slurm`: the study as a Slurm job array over its shards and a merge job after it. Only this file
// knows Slurm: the array tasks and the merge job call the same `rmpkit study --shard` and `rmpkit merge`.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sys/wait.h>

#include "cli.hpp"
#include "rmpkit/errors.hpp"

namespace rmpkit::cli {

std::string shellQuoted(const std::string& text) {
  const bool plain = !text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                             "0123456789_./-=:,+@%") == std::string::npos;
  if (plain) return text;
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

namespace {

/// The #SBATCH lines every job of the study shares: its name, partition, time limit and log file.
std::string commonDirectives(const SlurmStudyRequest& request, const std::string& name, const std::string& log) {
  std::string text = "#SBATCH --job-name=" + name + "\n";
  if (!request.partition.empty()) text += "#SBATCH --partition=" + request.partition + "\n";
  if (!request.time.empty()) text += "#SBATCH --time=" + request.time + "\n";
  return text + "#SBATCH --output=" + shellQuoted(log) + "\n";
}

void writeScript(const std::string& path, const std::string& text) {
  {
    std::ofstream file(path);
    file << text;
    if (!file) throw Error(path + ": error: cannot write the Slurm job script");
  }
  std::filesystem::permissions(path, std::filesystem::perms::owner_exec | std::filesystem::perms::group_exec |
                                         std::filesystem::perms::others_exec, std::filesystem::perm_options::add);
}

/// Runs a shell command and returns its standard output (its messages go to stderr as they come); throws Error with
/// the exit status if it fails.
std::string runCapturing(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) throw Error("rmpkit study: error: cannot start '" + command + "'");
  std::string output;
  std::array<char, 4096> buffer{};
  for (std::size_t got; (got = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;)
    output.append(buffer.data(), got);
  const int status = pclose(pipe);
  if (status != 0) {
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    throw Error("rmpkit study: error: '" + command + "' failed (exit " + std::to_string(code) + ")" +
                (code == 127 ? "; is Slurm's sbatch on PATH (Debian: slurm-client)?" : "; its messages are above"));
  }
  return output;
}

/// The job id in sbatch --parsable's answer ("123" or "123;cluster").
std::string jobId(const std::string& answer, const std::string& command) {
  const std::string id = answer.substr(0, answer.find_first_of(";\n"));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    const std::string said = answer.substr(0, answer.find_last_not_of(" \n") + 1);
    throw Error("rmpkit study: error: '" + command + "' answered '" + said +
                "'; expected a job id (sbatch --parsable)");
  }
  return id;
}

}  // namespace

SlurmScripts writeSlurmScripts(const SlurmStudyRequest& request) {
  const std::string dir = request.out_dir + "/slurm";
  std::filesystem::create_directories(dir);
  const std::string name = "rmpkit-" + std::filesystem::path(request.study).stem().string();
  const std::string count = std::to_string(request.array_size);
  std::string study_command = shellQuoted(request.rmpkit) + " study " + shellQuoted(request.study) + " --out " +
                              shellQuoted(request.out_dir) + " --shard \"$SLURM_ARRAY_TASK_ID/" + count + "\" --jobs " +
                              std::to_string(request.cpus);
  if (!request.options.empty()) study_command += " " + request.options;
  SlurmScripts scripts{dir + "/shards.sbatch", dir + "/merge.sbatch", ""};
  writeScript(scripts.shards,
              "#!/bin/bash\n"
              "# " + request.study + " as a Slurm job array: task I runs shard I of " + count +
                  " (rmpkit study --slurm).\n"
              "# A shard whose CSV is complete already is not run again: resubmitting resumes.\n" +
                  commonDirectives(request, name, dir + "/shard-%a.log") +
                  "#SBATCH --array=1-" + count + "\n"
                  "#SBATCH --cpus-per-task=" + std::to_string(request.cpus) + "\n"
                  "exec " + study_command + "\n");
  writeScript(scripts.merge,
              "#!/bin/bash\n"
              "# Merges the shards of " + request.study + " into study.csv once every array task has succeeded.\n" +
                  commonDirectives(request, name + "-merge", dir + "/merge.log") +
                  "#SBATCH --cpus-per-task=1\n"
                  "exec " + shellQuoted(request.rmpkit) + " merge " + shellQuoted(request.out_dir) + "\n");
  scripts.submit = "array=$(sbatch --parsable " + shellQuoted(scripts.shards) +
                   ") && sbatch --dependency=afterok:${array%%;*} " + shellQuoted(scripts.merge);
  return scripts;
}

int runSlurmStudy(const SlurmStudyRequest& request) {
  const SlurmScripts scripts = writeSlurmScripts(request);
  std::cout << "wrote " << scripts.shards << " (" << request.array_size << " array tasks) and " << scripts.merge
            << " (after every task succeeded)\n";
  if (!request.submit) {
    std::cout << "submit with:\n  " << scripts.submit << "\n";
    return kExitOk;
  }
  const std::string submit_array = "sbatch --parsable " + shellQuoted(scripts.shards);
  const std::string array = jobId(runCapturing(submit_array), submit_array);
  const std::string submit_merge = "sbatch --parsable --dependency=afterok:" + array + " " + shellQuoted(scripts.merge);
  const std::string merge = jobId(runCapturing(submit_merge), submit_merge);
  std::cout << "submitted the array as job " << array << " and the merge as job " << merge << " (afterok:" << array
            << "); the table: " << request.out_dir << "/study.csv, the logs: " << request.out_dir << "/slurm/\n";
  return kExitOk;
}

}  // namespace rmpkit::cli
