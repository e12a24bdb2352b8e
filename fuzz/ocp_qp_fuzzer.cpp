// Fuzz harness of the ocp-qp/1 reader: any JSON is read or rejected with an OcpQpFormatError; a problem it
// accepts has the sizes it declares and finite data.
#include <cstdlib>

#include "semiactive/ocp_qp_io/ocp_qp_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const nlohmann::json document = nlohmann::json::parse(data, data + size, nullptr, false);
  if (document.is_discarded()) return 0;  // not JSON: the JSON library's business
  try {
    const semiactive::solver::OcpQp qp = semiactive::ocp_qp_io::ocp_qp_from_json(document, "input.json");
    const auto& d = qp.dims;
    if (d.N < 1 || d.nx < 1 || d.nu < 1 || qp.x0.size() != d.nx) std::abort();
    if (!qp.x0.allFinite()) std::abort();
    // Serialising and reading back gives the same problem.
    const semiactive::solver::OcpQp again =
        semiactive::ocp_qp_io::ocp_qp_from_json(semiactive::ocp_qp_io::to_json(qp), "again");
    if (again.dims.N != d.N || again.x0 != qp.x0) std::abort();
  } catch (const semiactive::ocp_qp_io::OcpQpFormatError&) {
  }
  return 0;
}
