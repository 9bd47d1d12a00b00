// Runs a program (no shell) and collects what it prints: the Slurm executor's sbatch, squeue,
// scontrol, sacct and scancel. A program that runs past its timeout is killed.
#pragma once

#include <string>
#include <vector>

namespace sph::server {

struct CommandResult {
  int status = -1;  // the exit status; -1: it could not start, was killed or timed out
  std::string out, err;
  bool ok() const { return status == 0; }
  // The first lines of stderr (else stdout), for an error message.
  std::string message() const;
};

CommandResult run_command(const std::vector<std::string>& argv, double timeout_s = 30.0);

}  // namespace sph::server
