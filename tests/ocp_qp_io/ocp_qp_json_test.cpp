#include "semiactive/ocp_qp_io/ocp_qp_json.hpp"

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "random_ocp_qp.hpp"

namespace semiactive::ocp_qp_io {
namespace {

using nlohmann::json;
using solver::kInfinity;
using solver::OcpQp;
using solver::QpDimensions;

json minimal() {
  return json::parse(R"({"format": "ocp-qp/1", "N": 2, "nx": 2, "nu": 1, "x0": [1, 0],
    "stages": [ {"A": [[1, 0.1], [0, 1]], "B": [[0], [0.1]], "R": [[1]], "Q": [[1, 0], [0, 1]],
                 "lbu": [-1], "ubu": [1]},
                {"A": [[1, 0.1], [0, 1]], "B": [[0], [0.1]], "R": [[1]], "lbu": [null], "ubu": [1],
                 "lbx": [-5, null]} ],
    "terminal": {"Q": [[10, 0], [0, 10]]} })");
}

std::string error_of(const json& doc) {
  try {
    ocp_qp_from_json(doc, "t.json");
  } catch (const OcpQpFormatError& e) {
    return e.what();
  }
  return "";
}

TEST(OcpQpJson, ReadsMissingDataAsZeroAndUnbounded) {
  const OcpQp qp = ocp_qp_from_json(minimal());
  EXPECT_EQ(qp.dims, (QpDimensions{2, 2, 1}));
  EXPECT_EQ(qp.b[0], Eigen::Vector2d::Zero());
  EXPECT_EQ(qp.S[1].norm(), 0.0);
  EXPECT_EQ(qp.Q[1].norm(), 0.0);
  EXPECT_EQ(qp.lbu[1][0], -kInfinity);
  EXPECT_EQ(qp.lbx[1][0], -5.0);
  EXPECT_EQ(qp.lbx[1][1], -kInfinity);
  EXPECT_EQ(qp.ubx[2][0], kInfinity);
  EXPECT_EQ(qp.Q[2](1, 1), 10.0);
}

TEST(OcpQpJson, RoundTripPreservesProblem) {
  const OcpQp qp = solver::testing::random_ocp_qp(QpDimensions{4, 3, 2}, 17);
  const OcpQp back = ocp_qp_from_json(json::parse(to_json(qp).dump()));
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(back.A[k], qp.A[k]);
    EXPECT_EQ(back.B[k], qp.B[k]);
    EXPECT_EQ(back.S[k], qp.S[k]);
    EXPECT_EQ(back.lbu[k], qp.lbu[k]);
    EXPECT_EQ(back.ubu[k], qp.ubu[k]);
  }
  for (std::size_t k = 1; k <= 4; ++k) {
    EXPECT_EQ(back.Q[k], qp.Q[k]);
    EXPECT_EQ(back.lbx[k], qp.lbx[k]);
    EXPECT_EQ(back.ubx[k], qp.ubx[k]);
  }
  const auto file = std::filesystem::temp_directory_path() / "semiactive_ocp_qp_roundtrip.json";
  write_ocp_qp(qp, file);
  EXPECT_EQ(read_ocp_qp(file).A[2], qp.A[2]);
  std::filesystem::remove(file);
}

TEST(OcpQpJson, ErrorsNameFieldStageAndFault) {
  json d = minimal();
  d["stages"][1]["B"] = json::parse("[[0, 1], [0.1, 2]]");
  EXPECT_NE(error_of(d).find("stages[1].B row 0: has 2 entries, expected nu = 1"), std::string::npos)
      << error_of(d);
  d = minimal();
  d["format"] = "ocp-qp/2";
  EXPECT_NE(error_of(d).find("format"), std::string::npos);
  d = minimal();
  d.erase("nx");
  EXPECT_NE(error_of(d).find("missing field \"nx\""), std::string::npos);
  d = minimal();
  d["stages"][0]["q"] = json::parse("[1, null]");
  EXPECT_NE(error_of(d).find("stages[0].q[1]: null is only allowed in bound lists"), std::string::npos)
      << error_of(d);
  d = minimal();
  d["stages"][1]["lbu"] = json::parse("[2]");
  EXPECT_NE(error_of(d).find("stages[1].lbu/ubu[0]: empty"), std::string::npos) << error_of(d);
  d = minimal();
  d["stages"].erase(1);
  EXPECT_NE(error_of(d).find("stages: has 1 entries, expected N = 2"), std::string::npos) << error_of(d);
  d = minimal();
  d["stages"][0]["Rr"] = 1;
  EXPECT_NE(error_of(d).find("unknown field \"Rr\""), std::string::npos);
  d = minimal();
  d["stages"][0]["A"][1][0] = "x";
  EXPECT_NE(error_of(d).find("stages[0].A row 1[0]: expected a number, found string"), std::string::npos)
      << error_of(d);
  d = minimal();
  d["terminal"]["q"] = json::parse("[1]");
  EXPECT_NE(error_of(d).find("terminal.q: has 1 entries, expected nx = 2"), std::string::npos) << error_of(d);
  EXPECT_THROW(read_ocp_qp("/nonexistent/qp.json"), OcpQpFormatError);
}

TEST(OcpQpJson, GeneralRowsAreReadPaddedToTheLargestStageAndWrittenBack) {
  json d = minimal();
  // Stage 0: one row of [x; u] bounded above; stage 1: two rows of x, one of them unbounded below and above;
  // terminal: a travel x_0 - x_1 bounded on both sides.
  d["stages"][0]["C"] = json::parse("[[0, 2]]");
  d["stages"][0]["D"] = json::parse("[[1]]");
  d["stages"][0]["ug"] = json::parse("[3]");
  d["stages"][1]["C"] = json::parse("[[1, 0], [0, 1]]");
  d["stages"][1]["lg"] = json::parse("[-1, null]");
  d["terminal"]["C"] = json::parse("[[1, -1]]");
  d["terminal"]["lg"] = json::parse("[-0.5]");
  d["terminal"]["ug"] = json::parse("[0.5]");
  const OcpQp qp = ocp_qp_from_json(d);
  EXPECT_EQ(qp.dims.ng, 2);
  EXPECT_EQ(qp.dims.ng_terminal, 1);
  EXPECT_EQ(qp.C[0](0, 1), 2.0);
  EXPECT_EQ(qp.D[0](0, 0), 1.0);
  EXPECT_EQ(qp.ug[0][0], 3.0);
  EXPECT_EQ(qp.lg[0][0], -kInfinity);
  EXPECT_EQ(qp.C[0].row(1).norm(), 0.0);  // the padding row: zero and unbounded
  EXPECT_EQ(qp.lg[0][1], -kInfinity);
  EXPECT_EQ(qp.ug[0][1], kInfinity);
  EXPECT_EQ(qp.D[1].norm(), 0.0);  // missing D: zero
  EXPECT_EQ(qp.lg[1][0], -1.0);
  EXPECT_EQ(qp.lg[1][1], -kInfinity);
  EXPECT_EQ(qp.C[2](0, 1), -1.0);
  EXPECT_EQ(qp.ug[2][0], 0.5);
  const OcpQp back = ocp_qp_from_json(json::parse(to_json(qp).dump()));
  EXPECT_EQ(back.dims, qp.dims);
  for (std::size_t k = 0; k <= 2; ++k) {
    EXPECT_EQ(back.C[k], qp.C[k]);
    EXPECT_EQ(back.lg[k], qp.lg[k]);
    EXPECT_EQ(back.ug[k], qp.ug[k]);
    if (k < 2) {
      EXPECT_EQ(back.D[k], qp.D[k]);
    }
  }
}

TEST(OcpQpJson, GeneralRowErrorsNameTheStageAndTheDisagreement) {
  json d = minimal();
  d["stages"][1]["C"] = json::parse("[[1, 0], [0, 1]]");
  d["stages"][1]["ug"] = json::parse("[1]");
  EXPECT_NE(error_of(d).find("stages[1].ug: has 1 rows, but C has 2"), std::string::npos) << error_of(d);
  d = minimal();
  d["stages"][0]["D"] = json::parse("[[1, 2]]");
  EXPECT_NE(error_of(d).find("stages[0].D row 0: has 2 entries, expected nu = 1"), std::string::npos)
      << error_of(d);
  d = minimal();
  d["stages"][0]["C"] = json::parse("[[1, 0]]");
  d["stages"][0]["lg"] = json::parse("[2]");
  d["stages"][0]["ug"] = json::parse("[1]");
  EXPECT_NE(error_of(d).find("stages[0].lg/ug[0]: empty or degenerate interval"), std::string::npos)
      << error_of(d);
  d = minimal();
  d["terminal"]["D"] = json::parse("[[1]]");
  EXPECT_NE(error_of(d).find("terminal: unknown field \"D\""), std::string::npos) << error_of(d);
}

TEST(OcpQpJson, ExampleDataFilesParse) {
  const std::filesystem::path dir = SEMIACTIVE_DATA_DIR "/qp";
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    EXPECT_NO_THROW(read_ocp_qp(entry.path())) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 1);
}

}  // namespace
}  // namespace semiactive::ocp_qp_io
