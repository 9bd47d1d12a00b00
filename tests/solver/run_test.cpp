// A whole run through the driver interface: outputs written (summary, CSV, HDF5 snapshots with
// the XDMF index), a restart from a checkpoint that continues bit-identically, cancellation,
// and a blow-up stopped with a message naming time, step and particle.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <filesystem>
#include <fstream>

#include "channel_cases.hpp"
#include "sph/case.hpp"
#include "sph/case_error.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"
#include "test_cases.hpp"

namespace sph {
namespace {

namespace fs = std::filesystem;

Simulation make(const nlohmann::json& j, const fs::path& out = {}) {
  RunOptions o;
  o.out_dir = out;
  o.threads = 2;
  return assemble(make_scene(Case::from_json(j)), o);
}

class Recorder : public Observer {
 public:
  void on_sample(const Sample& s) override { samples.push_back(s); }
  void on_snapshot(const SnapshotInfo& s) override { snapshots.push_back(s); }
  void on_checkpoint(const CheckpointInfo& c) override { checkpoints.push_back(c); }
  void on_finished(const nlohmann::json& s) override { summary = s; }
  void on_failed(const std::string& m) override { failure = m; }
  std::vector<Sample> samples;
  std::vector<SnapshotInfo> snapshots;
  std::vector<CheckpointInfo> checkpoints;
  nlohmann::json summary;
  std::string failure;
};

// Records, and asks the run to suspend (checkpoint and stop) at its n-th sample.
class SuspendAt : public Recorder {
 public:
  SuspendAt(RunControl& c, std::size_t n) : control_(c), n_(n) {}
  void on_sample(const Sample& s) override {
    Recorder::on_sample(s);
    if (samples.size() == n_) control_.suspend = true;
  }

 private:
  RunControl& control_;
  std::size_t n_;
};

TEST(Run, WritesSummaryDiagnosticsAndSnapshots) {
  const fs::path out = test::fresh_dir("outputs");
  nlohmann::json j = test::taylor_green_case(0.05, 0.4);
  j["output"] = {{"every", 0.1}, {"snapshot_every", 0.2}};
  Simulation sim = make(j, out);
  Recorder rec;
  RunControl control;
  EXPECT_EQ(sim.run(rec, control), RunOutcome::kFinished);

  ASSERT_EQ(rec.samples.size(), 5u);  // t = 0, 0.1, ..., 0.4
  for (std::size_t k = 0; k < rec.samples.size(); ++k) EXPECT_DOUBLE_EQ(rec.samples[k].t, 0.1 * k);
  ASSERT_EQ(rec.snapshots.size(), 3u);  // t = 0, 0.2, 0.4
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(s, rec.summary);
  for (const char* k :
       {"case", "particles", "steps", "end_time", "wall_s", "pair_interactions",
        "interactions_per_s", "particle_steps_per_s", "modules", "diagnostics", "errors"}) {
    EXPECT_TRUE(s.contains(k)) << k;
  }
  EXPECT_EQ(s["particles"].get<std::size_t>(), sim.particles().size());
  EXPECT_GT(s["pair_interactions"].get<double>(), 0.0);
  for (const char* m : {"neighbours", "continuity", "momentum", "shifting", "integration"}) {
    EXPECT_GT(s["modules"][m].get<double>(), 0.0) << m;
  }
  EXPECT_TRUE(s["errors"].contains("velocity_l2"));

  std::ifstream csv(out / "diagnostics.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t,step,dt,", 0), 0u) << header;
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 5);

  const SnapshotData last = read_snapshot(out / "snapshots" / "000002.h5");
  EXPECT_DOUBLE_EQ(last.t, 0.4);
  EXPECT_DOUBLE_EQ(read_snapshot_time(out / "snapshots" / "000002.h5"), 0.4);
  for (const char* f : {"x", "y", "z", "vx", "vy", "p", "rho", "m", "id", "kind", "flags"}) {
    ASSERT_TRUE(last.fields.contains(f)) << f;
    EXPECT_EQ(last.fields.at(f).size(), sim.particles().size()) << f;
  }
  EXPECT_TRUE(fs::exists(out / "snapshots" / "snapshots.xmf"));
  std::ifstream xmf(out / "snapshots" / "snapshots.xmf");
  const std::string xml((std::istreambuf_iterator<char>(xmf)), {});
  // One N x 3 XYZ geometry and a velocity vector beside the scalars; every file holds /Step#0.
  EXPECT_NE(xml.find("GeometryType=\"XYZ\""), std::string::npos);
  EXPECT_EQ(xml.find("X_Y_Z"), std::string::npos);
  EXPECT_NE(xml.find("000002.h5:/xdmf/position"), std::string::npos);
  EXPECT_NE(xml.find("AttributeType=\"Vector\""), std::string::npos);
  EXPECT_NE(xml.find("000002.h5:/Step#0/vx"), std::string::npos);
  EXPECT_NE(xml.find("<Time Value=\"0.4\"/>"), std::string::npos);
  fs::remove_all(out);
}

TEST(Run, ListedSnapshotTimesAreWrittenAtThoseTimesAndNumberedInOrder) {
  // Off the grid of snapshot_every (0.2) and of the samples (0.1): the steps are shortened to land
  // on 0.137 and 0.31, and a restart between them still writes the second one, as file 3.
  const fs::path out = test::fresh_dir("listed_snapshots");
  nlohmann::json j = test::taylor_green_case(0.05, 0.4);
  j["output"] = {{"every", 0.1}, {"snapshot_every", 0.2}, {"snapshot_times", {0.137, 0.31}}};
  RunControl control;
  SuspendAt first_rec(control, 3);  // at t = 0.2, after the snapshots at 0, 0.137 and 0.2
  Simulation first = make(j, out);
  ASSERT_EQ(first.run(first_rec, control), RunOutcome::kSuspended);
  RunOptions o;
  o.out_dir = out;
  o.threads = 2;
  Simulation second = restart(out / "checkpoint.h5", o);
  Recorder rec;
  RunControl go;
  ASSERT_EQ(second.run(rec, go), RunOutcome::kFinished);

  std::vector<SnapshotInfo> all = first_rec.snapshots;
  all.insert(all.end(), rec.snapshots.begin(), rec.snapshots.end());
  const std::vector<double> want = {0.0, 0.137, 0.2, 0.31, 0.4};
  ASSERT_EQ(all.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    EXPECT_EQ(all[k].index, static_cast<int>(k));
    EXPECT_DOUBLE_EQ(all[k].t, want[k]) << k;
    EXPECT_DOUBLE_EQ(read_snapshot(out / "snapshots" / fmt::format("{:06d}.h5", k)).t, want[k]);
  }
  // The samples stay on their own grid.
  ASSERT_EQ(first_rec.samples.size() + rec.samples.size(), 5u);
  EXPECT_DOUBLE_EQ(rec.samples.back().t, 0.4);
  fs::remove_all(out);
}

TEST(Run, AMalformedSnapshotTimeListNamesItsEntry) {
  nlohmann::json j = test::taylor_green_case(0.05, 0.4);
  j["output"] = {{"every", 0.1}, {"snapshot_times", {0.2, 0.1}}};
  try {
    Case::from_json(j);
    FAIL() << "a descending list was accepted";
  } catch (const CaseError& e) {
    EXPECT_NE(std::string(e.what()).find("/output/snapshot_times/1"), std::string::npos)
        << e.what();
  }
}

// Where the sample and snapshot grids meet, k·every and j·snapshot_every round a few ulps apart
// (45 · 0.04 = 1.8 > 6 · 0.3): the step lands on both at once, with no step of 10⁻¹⁶ between.
TEST(Run, OutputGridsThatMeetTakeNoStepOfAFewUlps) {
  nlohmann::json j = test::taylor_green_case(0.05, 1.85, 0.001);
  j["output"] = {{"every", 0.04}, {"snapshot_every", 0.3}};
  ASSERT_NE(45 * 0.04, 6 * 0.3);  // the rounding this test is about
  const fs::path out = test::fresh_dir("grids");
  Simulation sim = make(j, out);
  Recorder r;
  RunControl control;
  ASSERT_EQ(sim.run(r, control), RunOutcome::kFinished);
  const double dt_max = r.summary.at("dt").at("max").get<double>();
  EXPECT_GT(r.summary.at("dt").at("min").get<double>(), 1e-6 * dt_max);
  // Every output time still has its sample and its snapshot: 0, 0.04, ..., 1.84 and the end;
  // 0, 0.3, ..., 1.8 and the end.
  EXPECT_EQ(r.samples.size(), 48u);
  ASSERT_EQ(r.snapshots.size(), 8u);
  EXPECT_EQ(r.snapshots[6].t, r.samples[45].t);
  EXPECT_NEAR(r.snapshots[6].t, 1.8, 1e-12);
  fs::remove_all(out);
}

TEST(Run, RestartFromACheckpointContinuesBitIdentically) {
  const fs::path out = test::fresh_dir("restart");
  fs::create_directories(out);
  const nlohmann::json j = test::taylor_green_case(0.05, 1.0);
  Simulation uninterrupted = make(j);
  for (int s = 0; s < 25; ++s) uninterrupted.step();
  uninterrupted.write_checkpoint(out / "checkpoint.h5");
  for (int s = 0; s < 25; ++s) uninterrupted.step();

  RunOptions o;
  o.threads = 2;
  Simulation resumed = restart(out / "checkpoint.h5", o);
  EXPECT_EQ(resumed.steps(), 25);
  for (int s = 0; s < 25; ++s) resumed.step();
  EXPECT_EQ(resumed.time(), uninterrupted.time());
  EXPECT_EQ(resumed.steps(), uninterrupted.steps());
  test::expect_identical(resumed.particles(), uninterrupted.particles());
  fs::remove_all(out);
}

TEST(Run, RestartOfAnOpenChannelWithABodyContinuesBitIdentically) {
  // Particles come in and go out, the outlet pressure follows the buffer's velocity, the body's
  // ghosts follow the fluid: the checkpoint must hold all they decide on.
  const fs::path out = test::fresh_dir("restart_channel");
  fs::create_directories(out);
  nlohmann::json j = test::channel_case(0.1, 2.0, 100.0, -2.0, 3.0, 3.0);
  j["inflow"]["ramp_time"] = 0.2;
  Simulation uninterrupted = make(j);
  for (int s = 0; s < 60; ++s) uninterrupted.step();
  uninterrupted.write_checkpoint(out / "checkpoint.h5");
  for (int s = 0; s < 60; ++s) uninterrupted.step();
  const nlohmann::json summary = uninterrupted.summary();
  EXPECT_GT(summary["open_boundary"]["created"].get<double>(), 0.0);
  EXPECT_GT(summary["open_boundary"]["removed"].get<double>(), 0.0);

  RunOptions o;
  o.threads = 2;
  Simulation resumed = restart(out / "checkpoint.h5", o);
  for (int s = 0; s < 60; ++s) resumed.step();
  EXPECT_EQ(resumed.time(), uninterrupted.time());
  test::expect_identical(resumed.particles(), uninterrupted.particles());
  fs::remove_all(out);
}

TEST(Run, SuspendedRunResumesToTheSameEnd) {
  const fs::path a = test::fresh_dir("whole"), b = test::fresh_dir("suspended");
  const nlohmann::json j = test::taylor_green_case(0.05, 0.5);
  Simulation whole = make(j, a);
  Recorder ra;
  RunControl ca;
  whole.run(ra, ca);

  // Suspend at the third sample: a checkpoint is written, the run stops, a restart finishes it.
  RunControl cb;
  SuspendAt rb(cb, 3);
  Simulation first = make(j, b);
  EXPECT_EQ(first.run(rb, cb), RunOutcome::kSuspended);
  ASSERT_EQ(rb.checkpoints.size(), 1u);
  RunOptions o;
  o.out_dir = b;
  o.threads = 2;
  Simulation second = restart(b / "checkpoint.h5", o);
  Recorder rc;
  RunControl cc;
  EXPECT_EQ(second.run(rc, cc), RunOutcome::kFinished);

  test::expect_identical(second.particles(), whole.particles());
  // The resumed run does not emit the samples already recorded.
  ASSERT_FALSE(rc.samples.empty());
  EXPECT_GT(rc.samples.front().t, rb.samples.back().t);
  EXPECT_EQ(rb.samples.size() + rc.samples.size(), ra.samples.size());
  // diagnostics.csv holds every sample once.
  std::ifstream csv(b / "diagnostics.csv");
  std::string line;
  int rows = -1;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, static_cast<int>(ra.samples.size()));
  fs::remove_all(a);
  fs::remove_all(b);
}

// The first column of every data row of a CSV file.
std::vector<double> csv_times(const fs::path& file) {
  std::ifstream csv(file);
  std::string line;
  std::getline(csv, line);
  std::vector<double> t;
  while (std::getline(csv, line)) t.push_back(std::stod(line.substr(0, line.find(','))));
  return t;
}

TEST(Run, RestartAfterACrashRewritesTheRowsPastTheCheckpointOnce) {
  const fs::path a = test::fresh_dir("crash_whole"), b = test::fresh_dir("crash");
  const nlohmann::json j = test::taylor_green_case(0.05, 0.5);
  Simulation whole = make(j, a);
  Recorder ra;
  RunControl ca;
  whole.run(ra, ca);

  // A run suspended at its second sample (checkpoint written), resumed and finished: then a
  // restart from that same checkpoint, as after a crash, finds rows past the checkpoint's time.
  RunControl cb;
  SuspendAt rb(cb, 2);
  Simulation first = make(j, b);
  ASSERT_EQ(first.run(rb, cb), RunOutcome::kSuspended);
  fs::copy_file(b / "checkpoint.h5", b / "saved.h5");
  RunOptions o;
  o.out_dir = b;
  o.threads = 2;
  for (int pass = 0; pass < 2; ++pass) {
    Simulation again = restart(b / (pass == 0 ? "checkpoint.h5" : "saved.h5"), o);
    Recorder rc;
    RunControl cc;
    EXPECT_EQ(again.run(rc, cc), RunOutcome::kFinished);
    ASSERT_EQ(csv_times(b / "diagnostics.csv").size(), ra.samples.size()) << "pass " << pass;
  }
  EXPECT_EQ(csv_times(b / "diagnostics.csv"), csv_times(a / "diagnostics.csv"));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Run, CancelStopsAtTheNextStep) {
  Simulation sim = make(test::taylor_green_case(0.05, 10.0));
  class CancelAtFirstSample : public Recorder {
   public:
    explicit CancelAtFirstSample(RunControl& c) : control_(c) {}
    void on_sample(const Sample& s) override {
      Recorder::on_sample(s);
      control_.cancel = true;
    }
    RunControl& control_;
  };
  RunControl control;
  CancelAtFirstSample rec(control);
  EXPECT_EQ(sim.run(rec, control), RunOutcome::kCancelled);
  EXPECT_EQ(sim.steps(), 0);
}

TEST(Run, BlowUpStopsWithTimeStepAndParticle) {
  // Sound slower than the flow: density leaves [0.5, 2] rho0 within a few steps.
  nlohmann::json j = test::taylor_green_case(0.05, 5.0);
  j["fluid"]["c0"] = 0.3;
  j["scheme"]["shifting"] = false;
  Simulation sim = make(j);
  Recorder rec;
  RunControl control;
  try {
    sim.run(rec, control);
    FAIL() << "the run did not blow up";
  } catch (const SimulationError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("blow-up at t = "), std::string::npos) << m;
    EXPECT_NE(m.find(", step "), std::string::npos) << m;
    EXPECT_NE(m.find("particle "), std::string::npos) << m;
    EXPECT_EQ(rec.failure, m);
    EXPECT_LT(sim.time(), 5.0);
  }
}

}  // namespace
}  // namespace sph
