# Reading and writing ocp-qp/1 (JSON) files of the solver's OcpQp, one layer above the solver: the real-time
# core has no JSON and no file I/O. Files are written through the one atomic writer (files).
semiactive_add_component(ocp_qp_io DEPENDS semiactive_solver nlohmann_json::nlohmann_json PRIVATE_DEPENDS semiactive_files)
