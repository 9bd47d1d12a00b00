// run_command, through which the Slurm executor calls sbatch, squeue, scontrol and scancel.
#include <gtest/gtest.h>

#include <chrono>

#include "sph/server/command.hpp"

namespace sph::server {
namespace {

TEST(Command, CollectsStdoutStderrAndTheExitStatus) {
  const auto r = run_command({"sh", "-c", "echo out; echo err >&2; exit 3"});
  EXPECT_EQ(r.status, 3);
  EXPECT_EQ(r.out, "out\n");
  EXPECT_EQ(r.err, "err\n");
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "err");
}

TEST(Command, AProgramThatCannotStartOrRunsTooLongFails) {
  const auto missing = run_command({"/nonexistent/sbatch"});
  EXPECT_EQ(missing.status, 127);
  const auto start = std::chrono::steady_clock::now();
  const auto slow = run_command({"sleep", "30"}, 0.3);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
  EXPECT_EQ(slow.status, -1);
  EXPECT_NE(slow.message().find("did not finish within"), std::string::npos) << slow.message();
}

}  // namespace
}  // namespace sph::server
