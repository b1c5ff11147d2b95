// Checkpoints through the reefsph program: an output folder holding a run
// is not overwritten without --force; a resume must be the same scene; a
// damaged latest checkpoint falls back to the one before it, says so, and
// still gives the uninterrupted run's rows; an id past 32 bits is refused;
// a complete run has nothing to resume. (The
// bitwise restart equivalence of particles and every file, serial and over
// ranks, is in test_mpi_equivalence.)
#include <gtest/gtest.h>
#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/cli_support.hpp"
#include "tests/h5_support.hpp"

namespace {

using reefsph::testing::Result;
using reefsph::testing::run;
using reefsph::testing::slurp;
using reefsph::testing::temp_dir;
namespace fs = std::filesystem;

// 220 steps of the dam break (dt = 9.125e-6 s), a row every 5 steps, a
// checkpoint every 44: small enough for a unit test, long enough for two
// checkpoints before a stop at step 100.
const std::string kRun =
    "run dam-break --quiet --threads 1 --set time.end=0.002 --set output.diagnostics_interval=0.00004 "
    "--set output.snapshot_interval=0.0008 --set output.checkpoint_interval=0.0004";

// Rewrite a checkpoint's /meta (its run record) through `edit`: a
// checkpoint as an earlier binary would have written it.
template <class Edit>
void rewrite_meta(const fs::path& ck, Edit edit) {
  const hid_t f = H5Fopen(ck.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const auto text = reefsph::testing::read<char>(f, "/meta", H5T_NATIVE_CHAR);
  auto meta = nlohmann::json::parse(std::string(text.begin(), text.end()));
  edit(meta);
  const std::string older = meta.dump();
  ASSERT_GE(H5Ldelete(f, "/meta", H5P_DEFAULT), 0);
  const hsize_t n = older.size();
  const hid_t sp = H5Screate_simple(1, &n, nullptr);
  const hid_t ds = H5Dcreate2(f, "/meta", H5T_NATIVE_CHAR, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_CHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, older.data()), 0);
  H5Dclose(ds);
  H5Sclose(sp);
  H5Fclose(f);
}

}  // namespace

TEST(Checkpoint, PreviousRunIsKeptUnlessForced) {
  const auto dir = temp_dir("force");
  ASSERT_EQ(run(kRun + " --out " + dir.string()).code, 0);
  const std::string before = slurp(dir / "run.json");
  const Result again = run(kRun + " --out " + dir.string());
  EXPECT_EQ(again.code, 2) << again.output;
  EXPECT_NE(again.output.find("holds a previous run"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("--force"), std::string::npos) << again.output;
  EXPECT_EQ(slurp(dir / "run.json"), before) << "a refused run must leave the previous one as it was";
  // --force starts afresh: a checkpoint left from the previous run (here its
  // older one) must not survive to be resumed from later.
  ASSERT_TRUE(fs::exists(dir / "checkpoint.prev.h5"));
  const Result forced = run(kRun + " --set time.end=0.0002 --force --out " + dir.string());
  EXPECT_EQ(forced.code, 0) << forced.output;
  EXPECT_FALSE(fs::exists(dir / "checkpoint.prev.h5"));
  EXPECT_TRUE(fs::exists(dir / "checkpoint.h5"));
}

TEST(Checkpoint, ResumeMustBeTheSameScene) {
  const auto dir = temp_dir("mismatch");
  const Result stop = run(kRun + " --stop-after-steps 100 --out " + dir.string());
  ASSERT_EQ(stop.code, 4) << stop.output;
  EXPECT_NE(stop.output.find("reefsph resume " + dir.string()), std::string::npos) << stop.output;
  const std::string diag = slurp(dir / "diagnostics.csv");
  for (const char* set : {"--set fluid.c0=40", "--set particles.dp=0.01"}) {
    const std::string change = set;
    const Result r = run("resume " + dir.string() + " --quiet " + change);
    EXPECT_EQ(r.code, 2) << r.output;
    const std::string key = change.substr(6, change.find('=') - 6);
    EXPECT_NE(r.output.find(key), std::string::npos) << r.output;
    EXPECT_EQ(slurp(dir / "diagnostics.csv"), diag) << "a refused resume must not touch the files";
  }
  // `run SCENE --resume DIR` with the scene it had continues it.
  const Result r = run(kRun + " --resume " + dir.string());
  EXPECT_EQ(r.code, 0) << r.output;
  const Result earlier = run("resume " + dir.string() + " --set time.end=0.001");
  EXPECT_EQ(earlier.code, 2) << "a time.end before the checkpoint: " << earlier.output;
}

TEST(Checkpoint, RunOfARelativeScenePathResumesFromAnyFolder) {
  // A scene file given relative to the working folder is reopened by its
  // absolute path; the resume must still find it the same scene.
  const auto dir = temp_dir("relative");
  fs::copy_file(fs::path(REEFSPH_SOURCE_DIR) / "scenes" / "dam-break.toml", dir / "my-scene.toml");
  std::string args = kRun;
  args.replace(args.find("dam-break"), 9, "my-scene.toml");
  const Result stop = reefsph::testing::run_command("cd " + dir.string() + " && " + REEFSPH_BINARY + " " + args +
                                                    " --stop-after-steps 100 --out run");
  ASSERT_EQ(stop.code, 4) << stop.output;
  const Result r = run("resume " + (dir / "run").string() + " --quiet");
  EXPECT_EQ(r.code, 0) << r.output;
}

TEST(Checkpoint, CheckpointOlderThanAKeyResumesWithTheBehaviourBeforeIt) {
  // A checkpoint written before wave.generation existed ran the linear
  // paddle: it resumes with "first-order" (the key's default) and refuses a
  // resume that asks for the second order. The older checkpoint is made by
  // taking the key out of a new one's /meta.
  const auto dir = temp_dir("older");
  const Result stop =
      run("run reef-tank --quiet --threads 1 --set settle.time=0.004 --set time.end=0.008 --set "
          "output.snapshot_interval=0 --stop-after-steps 30 --out " +
          dir.string());
  ASSERT_EQ(stop.code, 4) << stop.output;
  rewrite_meta(dir / "checkpoint.h5", [](nlohmann::json& meta) {
    ASSERT_EQ(meta.at("parameters").at("wave").at("generation"), "first-order");
    meta["parameters"]["wave"].erase("generation");
  });
  const Result second = run("resume " + dir.string() + " --quiet --set wave.generation=second-order");
  EXPECT_EQ(second.code, 2) << second.output;
  EXPECT_NE(second.output.find("wave.generation"), std::string::npos) << second.output;
  const Result r = run("resume " + dir.string() + " --quiet");
  EXPECT_EQ(r.code, 0) << r.output;
}

TEST(Checkpoint, RunOfAnEarlierDefaultResumesAsItRan) {
  // Delta-plus's pair terms were double unless asked until single became
  // its default (2026-12-25). A run of then, stopped with a checkpoint,
  // resumes in double, the checkpoint's precision, to the uninterrupted
  // double run's rows bit for bit; asking for single on the resume is
  // refused, naming the key. Such a run is made by asking for double and
  // taking that --set out of the checkpoint's record of the command (and,
  // for a checkpoint older than the key, the key out of its parameters).
  const std::string reef =
      "run reef-tank --quiet --threads 1 --set settle.time=0.004 --set time.end=0.008 --set "
      "output.snapshot_interval=0 --set output.diagnostics_interval=0.0004 --set scheme.pair_precision=double";
  const auto whole = temp_dir("double-whole");
  ASSERT_EQ(run(reef + " --out " + whole.string()).code, 0);
  for (const bool older_than_key : {false, true}) {
    const auto dir = temp_dir(older_than_key ? "double-before-key" : "double-then");
    const Result stop = run(reef + " --stop-after-steps 50 --out " + dir.string());
    ASSERT_EQ(stop.code, 4) << stop.output;
    rewrite_meta(dir / "checkpoint.h5", [&](nlohmann::json& meta) {
      auto& sets = meta.at("scene").at("sets");
      const auto before = sets.size();
      for (auto it = sets.begin(); it != sets.end();)
        it = *it == "scheme.pair_precision=double" ? sets.erase(it) : it + 1;
      ASSERT_EQ(sets.size(), before - 1) << meta.at("scene").dump();
      if (older_than_key) meta["parameters"]["scheme"].erase("pair_precision");
    });
    const std::string diag = slurp(dir / "diagnostics.csv");
    const Result single = run("resume " + dir.string() + " --quiet --set scheme.pair_precision=single");
    EXPECT_EQ(single.code, 2) << single.output;
    EXPECT_NE(single.output.find("scheme.pair_precision"), std::string::npos) << single.output;
    EXPECT_EQ(slurp(dir / "diagnostics.csv"), diag) << "a refused resume must not touch the files";
    const Result r = run("resume " + dir.string() + " --quiet");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(slurp(dir / "diagnostics.csv"), slurp(whole / "diagnostics.csv")) << older_than_key;
  }
}

TEST(Checkpoint, DamagedLatestCheckpointFallsBackToThePreviousOne) {
  const auto full = temp_dir("whole"), cut = temp_dir("damaged");
  ASSERT_EQ(run(kRun + " --out " + full.string()).code, 0);
  // Stopped at step 100: checkpoints at steps 88 (the previous) and 100.
  ASSERT_EQ(run(kRun + " --stop-after-steps 100 --out " + cut.string()).code, 4);
  ASSERT_TRUE(fs::exists(cut / "checkpoint.prev.h5"));
  std::ofstream(cut / "checkpoint.h5", std::ios::trunc) << "not HDF5: a disk that failed mid-write";
  const Result r = run("resume " + cut.string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.output;
  // Resumed from step 88, with the rows after it cut away and written again:
  // the same bytes as the run that was never stopped.
  EXPECT_EQ(slurp(cut / "diagnostics.csv"), slurp(full / "diagnostics.csv"));
  EXPECT_EQ(slurp(cut / "snapshots.xdmf"), slurp(full / "snapshots.xdmf"));
  // And it says so: on stderr and in run.json's record of the resume.
  EXPECT_NE(r.output.find("warning: resuming from " + (cut / "checkpoint.prev.h5").string()), std::string::npos)
      << r.output;
  const auto resumed = nlohmann::json::parse(slurp(cut / "run.json")).at("resumed").at(0);
  EXPECT_EQ(resumed.at("checkpoint"), "checkpoint.prev.h5");
  EXPECT_NE(resumed.value("skipped", "").find((cut / "checkpoint.h5").string()), std::string::npos) << resumed;
}

// Ids are 32 bits in memory and 64 in the file: an id past 32 bits (a file
// from elsewhere, or damaged) is refused with its value, not wrapped, and
// the previous checkpoint is resumed instead.
TEST(Checkpoint, IdPastThirtyTwoBitsIsRefused) {
  const auto dir = temp_dir("wide-id");
  ASSERT_EQ(run(kRun + " --stop-after-steps 100 --out " + dir.string()).code, 4);
  {
    const hid_t f = H5Fopen((dir / "checkpoint.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    auto id = reefsph::testing::read<unsigned long long>(f, "/particles/id", H5T_NATIVE_ULLONG);
    ASSERT_FALSE(id.empty());
    id[3] = 1ull << 40;
    const hid_t ds = H5Dopen2(f, "/particles/id", H5P_DEFAULT);
    ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_ULLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, id.data()), 0);
    H5Dclose(ds);
    H5Fclose(f);
  }
  const Result r = run("resume " + dir.string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("/particles/id: 1099511627776 is past the ids a run can number"), std::string::npos)
      << r.output;
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "run.json")).at("resumed").at(0).at("checkpoint"), "checkpoint.prev.h5");
}

TEST(Checkpoint, NothingToResume) {
  const auto dir = temp_dir("nothing");
  const Result none = run("resume " + dir.string());
  EXPECT_EQ(none.code, 2) << none.output;
  EXPECT_NE(none.output.find("no checkpoint"), std::string::npos) << none.output;
  EXPECT_EQ(run("resume " + (dir / "absent").string()).code, 2);
  ASSERT_EQ(run(kRun + " --out " + dir.string()).code, 0);
  const std::string diag = slurp(dir / "diagnostics.csv");
  const Result done = run("resume " + dir.string());
  EXPECT_EQ(done.code, 0) << done.output;
  EXPECT_NE(done.output.find("nothing to resume"), std::string::npos) << done.output;
  EXPECT_EQ(slurp(dir / "diagnostics.csv"), diag);
}

TEST(Checkpoint, WriteFailureKeepsTheLastCheckpoint) {
  // A file-size limit of 4,000 KiB (ulimit -f) makes the snapshot file's
  // write fail part-way (near step 120, after checkpoints at steps 44 and
  // 88), as a full disk would (ENOSPC and EFBIG reach the
  // run alike): the run must stop with a message naming the complete
  // checkpoint it can resume from, and the resume, without the limit, must
  // give the uninterrupted run's rows and snapshots.
  const auto full = temp_dir("unlimited"), cut = temp_dir("limited");
  const std::string dense = kRun + " --set output.snapshot_interval=0.00005";
  ASSERT_EQ(run(dense + " --out " + full.string()).code, 0);
  const Result r = reefsph::testing::run_shell("ulimit -f 4000; exec", dense + " --out " + cut.string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("the last checkpoint"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("reefsph resume " + cut.string()), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(cut / "checkpoint.h5.tmp"));
  const Result resumed = run("resume " + cut.string() + " --quiet");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_EQ(slurp(cut / "diagnostics.csv"), slurp(full / "diagnostics.csv"));
  EXPECT_EQ(slurp(cut / "snapshots.xdmf"), slurp(full / "snapshots.xdmf"));
}

TEST(Checkpoint, SettlingCheckpointsBySimulatedTime) {
  // 0.0008 s of settling (88 steps of dt = 9.125e-6 s) and a checkpoint
  // every 0.0004 s: the settling writes them at its steps 44 and 88 (the
  // half-step windows holding 0.0004 and 0.0008 s); the run proper, 0.0002 s
  // long, only its end one. So the checkpoint before the end is the
  // settling's last. A run that dies after it (the end's checkpoint lost)
  // resumes in the settling phase and writes the uninterrupted run's rows.
  const auto dir = temp_dir("settle-interval");
  const std::string settled = kRun + " --set settle.time=0.0008 --set time.end=0.0002";
  ASSERT_EQ(run(settled + " --out " + dir.string()).code, 0);
  ASSERT_TRUE(fs::exists(dir / "checkpoint.prev.h5"));
  const hid_t f = H5Fopen((dir / "checkpoint.prev.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const auto meta = reefsph::testing::read<char>(f, "/meta", H5T_NATIVE_CHAR);
  H5Fclose(f);
  EXPECT_NE(std::string(meta.begin(), meta.end()).find("\"phase\":\"settle\""), std::string::npos);
  const std::string diag = slurp(dir / "diagnostics.csv"), xdmf = slurp(dir / "snapshots.xdmf");
  std::ofstream(dir / "checkpoint.h5", std::ios::trunc) << "lost with the machine";
  const Result r = run("resume " + dir.string() + " --quiet");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(slurp(dir / "diagnostics.csv"), diag);
  EXPECT_EQ(slurp(dir / "snapshots.xdmf"), xdmf);
}
