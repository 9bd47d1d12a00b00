// What the Slurm executor reads from squeue and scontrol, and its files that are no results
// (label unit: no Slurm needed).
#include <gtest/gtest.h>

#include "sph/server/results.hpp"
#include "sph/server/slurm_executor.hpp"

namespace sph::server {
namespace {

TEST(SlurmParse, SqueueLinesWithTheirReasonAndFolder) {
  const auto jobs = parse_squeue(
      "12|RUNNING|None|job-3|/data/jobs/job-3\n"
      "13|PENDING|launch failed requeued held|job-4|/data/jobs/job 4\n"
      "garbage\n");
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[0].id, "12");
  EXPECT_EQ(jobs[0].state, "RUNNING");
  EXPECT_EQ(jobs[0].name, "job-3");
  EXPECT_EQ(jobs[1].reason, "launch failed requeued held");
  EXPECT_EQ(jobs[1].work_dir, "/data/jobs/job 4");
}

TEST(SlurmParse, ScontrolRecord) {
  const auto j = parse_scontrol(
      "JobId=42 JobName=job-7 UserId=root(0) JobState=CANCELLED Reason=None Dependency=(null) "
      "Requeue=1 Restarts=0 BatchFlag=1 ExitCode=0:15 WorkDir=/data/jobs/job-7\n");
  ASSERT_TRUE(j);
  EXPECT_EQ(j->id, "42");
  EXPECT_EQ(j->state, "CANCELLED");
  EXPECT_EQ(j->exit_code, "0:15");
  EXPECT_EQ(j->work_dir, "/data/jobs/job-7");
  EXPECT_FALSE(parse_scontrol("slurm_load_jobs error: Invalid job id specified\n"));
}

TEST(SlurmFiles, TheExecutorsHiddenFolderHoldsNoResults) {
  EXPECT_FALSE(is_result_path(".slurm/events.ndjson"));
  EXPECT_FALSE(is_result_path(".slurm/slurm.json"));
  EXPECT_FALSE(is_result_path("snapshots/.hidden.h5"));
  EXPECT_TRUE(is_result_path("snapshots/000001.h5"));
  EXPECT_TRUE(is_result_path("summary.json"));
}

}  // namespace
}  // namespace sph::server
