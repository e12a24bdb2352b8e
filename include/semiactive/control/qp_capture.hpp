#pragma once
/// The buffer through which an MPC law hands the QP of a chosen period to a recorder above the real-time
/// core (io::QpDumpRecorder writes them as files). The recorder makes the buffers at set-up with the law's
/// dimensions (LpvMpc::make_qp_captures); in compute() the law only copies into them, so recording
/// allocates nothing and does no I/O on the real-time path.
#include <cstdint>

#include "semiactive/solver/fmpc_info.hpp"
#include "semiactive/solver/ocp_qp.hpp"
#include "semiactive/solver/ocp_qp_solution.hpp"

namespace semiactive::control {

/// One control step's QP in stage-wise form (in the condensed formulation: the OcpQp of the same problem
/// with the plan simulated through it as its solution), with the solver's report.
struct QpCapture {
  std::int64_t step = 0;  ///< the control step to copy (0 = first compute() after construction or reset())
  solver::OcpQp qp;       ///< sized at set-up, overwritten when `step` is solved
  solver::OcpQpSolution solution;
  solver::FmpcInfo info;
  /// Set by the law when it copied `step`; the recorder clears it once it has taken the copy.
  bool captured = false;
};

}  // namespace semiactive::control
