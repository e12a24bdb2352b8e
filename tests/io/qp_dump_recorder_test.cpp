#include "semiactive/io/qp_dump_recorder.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "../control/mpc_test_support.hpp"
#include "../support/allocation_counter.hpp"
#include "../support/fresh_folder.hpp"
#include "../support/write_failure.hpp"
#include "semiactive/ocp_qp_io/ocp_qp_json.hpp"
#include "semiactive/solver/fmpc_solver.hpp"

namespace semiactive::io {
namespace {

namespace fs = std::filesystem;
using testing::SedanFixture;

/// lpv-mpc by name with the table's dump keys: the catalogue wraps it in its recorder.
QpDumpRecorder& recorder_of(control::Controller& law) {
  return dynamic_cast<QpDumpRecorder&>(law);
}

std::string dump_table(const std::string& steps, const fs::path& dir) {
  return "dump_steps = " + steps + "\ndump_dir = \"" + dir.string() + "\"\n";
}

/// The stage-wise QP lpv-mpc solved in its last compute(): from its prediction state (the car's 14 states
/// and the valve's force), over its road and its schedule.
solver::OcpQp last_qp(const control::LpvMpc& mpc) {
  solver::OcpQp qp = mpc.prediction().make_qp();
  mpc.prediction().update(qp, mpc.prediction_state(), mpc.road_sequence(), mpc.schedule());
  return qp;
}

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(QpDumpRecorder, WritesTheSolvedQpsAsOcpQpFilesWhenAsked) {
  SedanFixture f;
  const fs::path dir = testing::fresh_folder("qp_dump") / "dumps";
  testing::ParsedSettings t(dump_table("[2, 5]", dir));
  auto law = catalogue::make_controller("lpv-mpc", f.context, &t.table);
  QpDumpRecorder& recorder = recorder_of(*law);
  EXPECT_EQ(recorder.name(), "lpv-mpc");
  const model::CornerVector w = f.step_road(0.03);
  solver::OcpQp at5 = recorder.law().prediction().make_qp();
  for (int k = 0; k < 8; ++k) {
    const model::StateVector x = f.passive_state_after_step(10 + k, 0.03);
    law->compute({0.0, nullptr, &x, &w});
    if (k == 5) at5 = last_qp(recorder.law());
  }
  EXPECT_FALSE(fs::exists(dir));  // nothing written in compute(), not even the folder
  recorder.write();
  ASSERT_TRUE(fs::exists(dir / "lpv-mpc-step-000002.json"));
  ASSERT_TRUE(fs::exists(dir / "lpv-mpc-step-000002.solution.json"));
  const solver::OcpQp back = ocp_qp_io::read_ocp_qp(dir / "lpv-mpc-step-000005.json");
  ASSERT_EQ(back.x0.size(), at5.x0.size());
  EXPECT_TRUE(back.x0.isApprox(at5.x0));
  for (int k = 0; k < at5.dims.N; ++k) {
    EXPECT_TRUE(back.B[k].isApprox(at5.B[k]));
    EXPECT_TRUE(back.S[k].isApprox(at5.S[k]));
    EXPECT_TRUE(back.R[k].isApprox(at5.R[k]));
    EXPECT_TRUE(back.ubu[k].isApprox(at5.ubu[k]));
  }
  // the replayed QP is solved
  solver::FmpcSettings replay = solver::FmpcSettings::accurate();
  replay.check_convexity = false;  // the solver's PSD check rejects these PSD Hessians (lpv_mpc.cpp)
  solver::FmpcSolver s(back.dims, replay);
  EXPECT_EQ(s.solve(back).status, solver::SolverStatus::solved);
}

TEST(QpDumpRecorder, ResetWritesTheRunsQpsAndTheNextRunCapturesAgain) {
  SedanFixture f;
  const fs::path dir = testing::fresh_folder("qp_dump");
  testing::ParsedSettings t(dump_table("[1]", dir));
  auto law = catalogue::make_controller("lpv-mpc-exact", f.context, &t.table);
  const model::CornerVector w = f.step_road(0.03);
  const model::StateVector x1 = f.passive_state_after_step(10, 0.03),
                           x2 = f.passive_state_after_step(30, 0.03);
  for (const model::StateVector* x : {&x1, &x2}) law->compute({0.0, nullptr, x, &w});
  law->reset();  // the first run's step 1 (x2) is written here
  const fs::path file = dir / "lpv-mpc-exact-step-000001.json";
  ASSERT_TRUE(fs::exists(file));
  const std::string first = read(file);
  for (const model::StateVector* x : {&x2, &x1}) law->compute({0.0, nullptr, x, &w});
  law = nullptr;  // the destructor writes the second run's step 1 (x1)
  EXPECT_NE(read(file), first);
  EXPECT_NO_THROW(ocp_qp_io::read_ocp_qp(file));
}

TEST(QpDumpRecorder, RecordingAllocatesNothingInCompute) {
  SedanFixture f;
  // Every solver path: the condensed real-time and barrier-accurate ones (blocked, the default tuning),
  // FMPC's real-time and accurate modes (stage-wise, the slides' tuning).
  const std::vector<std::pair<std::string, std::string>> laws = {
      {"lpv-mpc", ""},
      {"lpv-mpc", "tuning = \"slides\"\nformulation = \"stagewise\"\n"},
      {"lpv-mpc-exact", ""},
      {"lpv-mpc-exact", "tuning = \"slides\"\n"}};
  for (const auto& [name, keys] : laws) {
    SCOPED_TRACE(name + " " + keys);
    const fs::path dir = testing::fresh_folder("qp_dump");
    testing::ParsedSettings t(dump_table("[0, 3, 20]", dir) + keys);
    auto law = catalogue::make_controller(name, f.context, &t.table);
    const model::CornerVector w = f.step_road(0.03);
    std::vector<model::StateVector> xs;
    for (int k = 1; k < 30; ++k) xs.push_back(f.passive_state_after_step(k, 0.03));
    model::StateVector nan_state = xs[0];
    nan_state(3) = std::nan("");
    {
      testing::AllocationCounter counter;
      for (const model::StateVector& x : xs) law->compute({0.0, nullptr, &x, &w});
      law->compute({0.0, nullptr, &nan_state, &w});
      EXPECT_EQ(counter.allocations(), 0u);
    }
    recorder_of(*law).write();
    for (const char* step : {"000000", "000003", "000020"})
      EXPECT_TRUE(fs::exists(dir / (name + "-step-" + step + ".solution.json"))) << step;
  }
}

TEST(QpDumpRecorder, AFailedWriteLeavesTheOldDumpWhole) {
  SedanFixture f;
  const fs::path dir = testing::fresh_folder("qp_dump");
  testing::ParsedSettings t(dump_table("[0]", dir));
  auto law = catalogue::make_controller("lpv-mpc", f.context, &t.table);
  const model::CornerVector w = f.step_road(0.03);
  const model::StateVector x = f.passive_state_after_step(10, 0.03);
  law->compute({0.0, nullptr, &x, &w});
  recorder_of(*law).write();
  const fs::path file = dir / "lpv-mpc-step-000000.json";
  const std::string old = read(file);
  law->reset();
  const model::StateVector other = f.passive_state_after_step(40, 0.03);
  law->compute({0.0, nullptr, &other, &w});
  {
    const testing::FileSizeLimit limit(64);
    EXPECT_THROW(recorder_of(*law).write(), std::runtime_error);
  }
  EXPECT_EQ(read(file), old);
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
}

TEST(QpDumpRecorder, TheFolderMustHaveAParent) {
  SedanFixture f;
  const fs::path dir = testing::fresh_folder("qp_dump") / "missing" / "dumps";
  testing::ParsedSettings t(dump_table("[0]", dir));
  auto law = catalogue::make_controller("lpv-mpc", f.context, &t.table);
  const model::CornerVector w = f.step_road(0.03);
  const model::StateVector x = f.passive_state_after_step(10, 0.03);
  law->compute({0.0, nullptr, &x, &w});
  try {
    recorder_of(*law).write();
    ADD_FAILURE() << "a chain of folders was made";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("dump_dir: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mkdir -p"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semiactive::io
