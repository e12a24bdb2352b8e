#pragma once
/// Which QPs of lpv-mpc / lpv-mpc-exact to write as files (io/qp_dump_recorder.hpp).
#include <cstdint>
#include <string>
#include <vector>

namespace semiactive::io {

struct QpDumpSettings {
  std::vector<std::int64_t> steps;  ///< control steps (0 = first compute() after reset), key `dump_steps`
  std::string directory = ".";      ///< key `dump_dir`: made when missing (its parent must exist)
};

}  // namespace semiactive::io
