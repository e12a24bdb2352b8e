#include "semiactive/ocp_qp_io/ocp_qp_json.hpp"

#include "semiactive/files/output_file.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace semiactive::ocp_qp_io {

using solver::FmpcInfo;
using solver::kInfinity;
using solver::OcpQp;
using solver::OcpQpSolution;
using solver::QpDimensions;

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw OcpQpFormatError(where + ": " + what);
}

std::string type_name(const json& j) {
  return j.type_name();
}

double number(const json& j, const std::string& where) {
  if (!j.is_number()) fail(where, "expected a number, found " + type_name(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(where, "not a finite number");
  return v;
}

Eigen::Index dimension(const json& doc, const char* key, const std::string& source) {
  if (!doc.contains(key)) fail(source, std::string("missing field \"") + key + "\"");
  const json& j = doc.at(key);
  if (!j.is_number_integer() || j.get<long long>() < 1)
    fail(source + ": " + key, "expected an integer >= 1, found " + j.dump());
  return static_cast<Eigen::Index>(j.get<long long>());
}

/// The sizes against kMaxQp*, before anything is allocated for them: a typing error (nx = 1e8) is an
/// error naming the field, not std::bad_alloc.
void check_size(const QpDimensions& d, const std::string& source) {
  const auto at_most = [&](const char* key, Eigen::Index value, Eigen::Index limit) {
    if (value > limit)
      fail(source + ": " + key,
           "is " + std::to_string(value) + ", at most " + std::to_string(limit) + " here");
  };
  at_most("N", d.N, kMaxQpHorizon);
  at_most("nx", d.nx, kMaxQpSize);
  at_most("nu", d.nu, kMaxQpSize);
  at_most("general rows (C, D, lg, ug) of a stage", d.ng, kMaxQpSize);
  at_most("general rows (C, lg, ug) of terminal", d.ng_terminal, kMaxQpSize);
  const double nx = static_cast<double>(d.nx), nu = static_cast<double>(d.nu), ng = static_cast<double>(d.ng);
  const double entries = static_cast<double>(d.N + 1) *
                         (nx * nx * 2 + nx * nu * 2 + nu * nu + ng * (nx + nu) + 6 * (nx + nu + ng));
  if (entries > kMaxQpEntries) {
    std::ostringstream text;
    text << "N = " << d.N << ", nx = " << d.nx << ", nu = " << d.nu << " and " << d.ng
         << " general rows make about " << entries << " numbers, at most " << kMaxQpEntries;
    fail(source + ": N, nx, nu", text.str());
  }
}

/// Reads an optional vector of length n into v (left unchanged when absent). Null entries -> null_value,
/// which is NaN (not allowed) for data vectors.
void read_vector(const json& obj, const char* key, Eigen::Index n, const char* size_name, Eigen::VectorXd& v,
                 const std::string& where, double null_value) {
  if (!obj.contains(key)) return;
  const json& j = obj.at(key);
  const std::string field = where + "." + key;
  if (j.is_null() && !std::isnan(null_value)) return;  // a null list: unbounded
  if (!j.is_array())
    fail(field, "expected a list of " + std::to_string(n) + " numbers, found " + type_name(j));
  if (static_cast<Eigen::Index>(j.size()) != n)
    fail(field,
         "has " + std::to_string(j.size()) + " entries, expected " + size_name + " = " + std::to_string(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const json& e = j[static_cast<std::size_t>(i)];
    const std::string ew = field + "[" + std::to_string(i) + "]";
    if (e.is_null()) {
      if (std::isnan(null_value)) fail(ew, "null is only allowed in bound lists");
      v[i] = null_value;
    } else if (e.is_number()) {
      v[i] = e.get<double>();
      if (std::isnan(v[i])) fail(ew, "NaN");
      if (std::isinf(v[i]) && std::isnan(null_value)) fail(ew, "not a finite number");
    } else if (e.is_string() && !std::isnan(null_value) &&
               (e.get<std::string>() == "inf" || e.get<std::string>() == "-inf" ||
                e.get<std::string>() == "Infinity" || e.get<std::string>() == "-Infinity")) {
      v[i] = e.get<std::string>()[0] == '-' ? -kInfinity : kInfinity;
    } else {
      fail(ew, "expected a number" + std::string(std::isnan(null_value) ? "" : " or null") + ", found " +
                   type_name(e));
    }
  }
}

void read_matrix(const json& obj, const char* key, Eigen::Index rows, Eigen::Index cols,
                 const char* rows_name, const char* cols_name, Eigen::MatrixXd& m, const std::string& where) {
  if (!obj.contains(key)) return;
  const json& j = obj.at(key);
  const std::string field = where + "." + key;
  if (!j.is_array())
    fail(field, "expected a list of " + std::to_string(rows) + " rows (" + rows_name + " x " + cols_name +
                    "), found " + type_name(j));
  if (static_cast<Eigen::Index>(j.size()) != rows)
    fail(field,
         "has " + std::to_string(j.size()) + " rows, expected " + rows_name + " = " + std::to_string(rows));
  for (Eigen::Index i = 0; i < rows; ++i) {
    const json& row = j[static_cast<std::size_t>(i)];
    const std::string rw = field + " row " + std::to_string(i);
    if (!row.is_array()) fail(rw, "expected a list of numbers, found " + type_name(row));
    if (static_cast<Eigen::Index>(row.size()) != cols)
      fail(rw, "has " + std::to_string(row.size()) + " entries, expected " + cols_name + " = " +
                   std::to_string(cols));
    for (Eigen::Index c = 0; c < cols; ++c)
      m(i, c) = number(row[static_cast<std::size_t>(c)], rw + "[" + std::to_string(c) + "]");
  }
}

void check_keys(const json& obj, std::initializer_list<const char*> allowed, const std::string& where) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || it.key() == a;
    if (!ok) fail(where, "unknown field \"" + it.key() + "\"");
  }
}

/// Entries of an optional list (rows of a matrix), -1 when absent.
Eigen::Index list_size(const json& obj, const char* key, const std::string& where) {
  if (!obj.contains(key)) return -1;
  const json& j = obj.at(key);
  if (j.is_null()) return -1;
  if (!j.is_array()) fail(where + "." + key, "expected a list, found " + type_name(j));
  return static_cast<Eigen::Index>(j.size());
}

/// The general rows of a stage object: the common row count of C, D (if with_d), lg and ug (0 if none
/// is given); they must agree.
Eigen::Index general_rows(const json& obj, bool with_d, const std::string& where) {
  Eigen::Index rows = -1;
  const char* first = nullptr;
  for (const char* key : {"C", "D", "lg", "ug"}) {
    if (!with_d && std::string(key) == "D") continue;
    const Eigen::Index n = list_size(obj, key, where);
    if (n < 0) continue;
    if (rows >= 0 && n != rows)
      fail(where + "." + key, "has " + std::to_string(n) + " rows, but " + first + " has " +
                                  std::to_string(rows) +
                                  " (the general rows lg <= C x + D u <= ug of a stage must agree)");
    rows = n;
    first = key;
  }
  return std::max<Eigen::Index>(rows, 0);
}

/// Reads the general rows of a stage object into the first `rows` rows of C, D (if given), lg, ug (the
/// others stay zero and unbounded).
void read_general_rows(const json& obj, Eigen::Index rows, Eigen::Index nx, Eigen::Index nu,
                       Eigen::MatrixXd& C, Eigen::MatrixXd* D, Eigen::VectorXd& lg, Eigen::VectorXd& ug,
                       const std::string& where) {
  if (rows == 0) return;
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(rows, nx);
  read_matrix(obj, "C", rows, nx, "rows", "nx", c, where);
  C.topRows(rows) = c;
  if (D) {
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(rows, nu);
    read_matrix(obj, "D", rows, nu, "rows", "nu", d, where);
    D->topRows(rows) = d;
  }
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(rows, -kInfinity),
                  hi = Eigen::VectorXd::Constant(rows, kInfinity);
  read_vector(obj, "lg", rows, "rows", lo, where, -kInfinity);
  read_vector(obj, "ug", rows, "rows", hi, where, kInfinity);
  for (Eigen::Index i = 0; i < rows; ++i)
    if (!(lo[i] < hi[i]))
      fail(where + ".lg/ug[" + std::to_string(i) + "]",
           "empty or degenerate interval: lg = " + std::to_string(lo[i]) +
               " >= ug = " + std::to_string(hi[i]));
  lg.head(rows) = lo;
  ug.head(rows) = hi;
}

json vector_json(const Eigen::VectorXd& v) {
  json j = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) j.push_back(v[i]);
  return j;
}

json bound_json(const Eigen::VectorXd& v) {
  json j = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (std::isfinite(v[i]))
      j.push_back(v[i]);
    else
      j.push_back(nullptr);
  }
  return j;
}

json matrix_json(const Eigen::MatrixXd& m) {
  json j = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(i, c));
    j.push_back(std::move(row));
  }
  return j;
}

/// The document's sizes, checked; `rows` gets the number of general rows each stage gives (the problem has
/// as many per stage as the stage with most, the others padded with unbounded rows).
QpDimensions read_dimensions(const json& doc, const std::string& source, std::vector<Eigen::Index>& rows) {
  if (!doc.is_object()) fail(source, "expected a JSON object, found " + type_name(doc));
  if (!doc.contains("format")) fail(source, "missing field \"format\" (expected \"ocp-qp/1\")");
  if (!doc.at("format").is_string() || doc.at("format").get<std::string>() != kOcpQpFormat)
    fail(source + ": format", "expected \"ocp-qp/1\", found " + doc.at("format").dump());
  check_keys(doc, {"format", "N", "nx", "nu", "x0", "stages", "terminal", "comment", "name"}, source);
  QpDimensions dims{dimension(doc, "N", source), dimension(doc, "nx", source), dimension(doc, "nu", source)};
  if (!doc.contains("stages")) fail(source, "missing field \"stages\"");
  if (doc.at("stages").is_array())
    for (std::size_t k = 0; k < doc.at("stages").size(); ++k) {
      const json& st = doc.at("stages")[k];
      rows.push_back(st.is_object() ? general_rows(st, true, source + ": stages[" + std::to_string(k) + "]")
                                    : 0);
      dims.ng = std::max(dims.ng, rows.back());
    }
  if (doc.contains("terminal") && doc.at("terminal").is_object())
    dims.ng_terminal = general_rows(doc.at("terminal"), false, source + ": terminal");
  check_size(dims, source);
  return dims;
}

/// Stage k (k < N) of the problem from its object st, with `rows` general rows.
void read_stage(const json& st, std::size_t k, Eigen::Index rows, OcpQp& qp, const std::string& where) {
  const QpDimensions& dims = qp.dims;
  const double nan = std::nan("");
  if (!st.is_object()) fail(where, "expected an object, found " + type_name(st));
  check_keys(st, {"A", "B", "b", "Q", "S", "R", "q", "r", "lbu", "ubu", "lbx", "ubx", "C", "D", "lg", "ug"},
             where);
  read_matrix(st, "A", dims.nx, dims.nx, "nx", "nx", qp.A[k], where);
  read_matrix(st, "B", dims.nx, dims.nu, "nx", "nu", qp.B[k], where);
  read_vector(st, "b", dims.nx, "nx", qp.b[k], where, nan);
  read_matrix(st, "Q", dims.nx, dims.nx, "nx", "nx", qp.Q[k], where);
  read_matrix(st, "S", dims.nu, dims.nx, "nu", "nx", qp.S[k], where);
  read_matrix(st, "R", dims.nu, dims.nu, "nu", "nu", qp.R[k], where);
  read_vector(st, "q", dims.nx, "nx", qp.q[k], where, nan);
  read_vector(st, "r", dims.nu, "nu", qp.r[k], where, nan);
  read_vector(st, "lbu", dims.nu, "nu", qp.lbu[k], where, -kInfinity);
  read_vector(st, "ubu", dims.nu, "nu", qp.ubu[k], where, kInfinity);
  read_general_rows(st, rows, dims.nx, dims.nu, qp.C[k], &qp.D[k], qp.lg[k], qp.ug[k], where);
  if (k > 0) {  // bounds on x_0 are ignored (but still checked for shape)
    read_vector(st, "lbx", dims.nx, "nx", qp.lbx[k], where, -kInfinity);
    read_vector(st, "ubx", dims.nx, "nx", qp.ubx[k], where, kInfinity);
  } else {
    Eigen::VectorXd ignored = Eigen::VectorXd::Zero(dims.nx);
    read_vector(st, "lbx", dims.nx, "nx", ignored, where, -kInfinity);
    read_vector(st, "ubx", dims.nx, "nx", ignored, where, kInfinity);
  }
  for (Eigen::Index i = 0; i < dims.nu; ++i)
    if (!(qp.lbu[k][i] < qp.ubu[k][i]))
      fail(where + ".lbu/ubu[" + std::to_string(i) + "]",
           "empty or degenerate interval: lbu = " + std::to_string(qp.lbu[k][i]) +
               " >= ubu = " + std::to_string(qp.ubu[k][i]));
  if (k > 0)
    for (Eigen::Index i = 0; i < dims.nx; ++i)
      if (!(qp.lbx[k][i] < qp.ubx[k][i]))
        fail(where + ".lbx/ubx[" + std::to_string(i) + "]",
             "empty or degenerate interval: lbx = " + std::to_string(qp.lbx[k][i]) +
                 " >= ubx = " + std::to_string(qp.ubx[k][i]));
}

/// The terminal stage of the problem from its object t.
void read_terminal(const json& t, OcpQp& qp, const std::string& where) {
  const QpDimensions& dims = qp.dims;
  const double nan = std::nan("");
  if (!t.is_object()) fail(where, "expected an object, found " + type_name(t));
  check_keys(t, {"Q", "q", "lbx", "ubx", "C", "lg", "ug"}, where);
  const auto N = static_cast<std::size_t>(dims.N);
  read_matrix(t, "Q", dims.nx, dims.nx, "nx", "nx", qp.Q[N], where);
  read_vector(t, "q", dims.nx, "nx", qp.q[N], where, nan);
  read_vector(t, "lbx", dims.nx, "nx", qp.lbx[N], where, -kInfinity);
  read_vector(t, "ubx", dims.nx, "nx", qp.ubx[N], where, kInfinity);
  read_general_rows(t, dims.ng_terminal, dims.nx, dims.nu, qp.C[N], nullptr, qp.lg[N], qp.ug[N], where);
  for (Eigen::Index i = 0; i < dims.nx; ++i)
    if (!(qp.lbx[N][i] < qp.ubx[N][i]))
      fail(where + ".lbx/ubx[" + std::to_string(i) + "]", "empty or degenerate interval");
}

}  // namespace

OcpQp ocp_qp_from_json(const json& doc, const std::string& source) {
  std::vector<Eigen::Index> rows;
  const QpDimensions dims = read_dimensions(doc, source, rows);
  OcpQp qp(dims);
  if (!doc.contains("x0")) fail(source, "missing field \"x0\"");
  read_vector(doc, "x0", dims.nx, "nx", qp.x0, source, std::nan(""));
  const json& stages = doc.at("stages");
  if (!stages.is_array())
    fail(source + ": stages", "expected a list of N objects, found " + type_name(stages));
  if (static_cast<Eigen::Index>(stages.size()) != dims.N)
    fail(source + ": stages",
         "has " + std::to_string(stages.size()) + " entries, expected N = " + std::to_string(dims.N));
  for (std::size_t k = 0; k < stages.size(); ++k)
    read_stage(stages[k], k, rows[k], qp, source + ": stages[" + std::to_string(k) + "]");
  if (doc.contains("terminal")) read_terminal(doc.at("terminal"), qp, source + ": terminal");
  return qp;
}

OcpQp read_ocp_qp(const std::filesystem::path& file) {
  std::error_code error;
  if (std::filesystem::exists(file, error) && !std::filesystem::is_regular_file(file, error))
    throw OcpQpFormatError(file.string() + ": not a regular file (a directory or a device)");
  std::ifstream in(file);
  if (!in) throw OcpQpFormatError(file.string() + ": cannot open file");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::parse_error& e) {
    throw OcpQpFormatError(file.string() + ": invalid JSON: " + e.what());
  }
  return ocp_qp_from_json(doc, file.string());
}

json to_json(const OcpQp& p) {
  json doc;
  doc["format"] = kOcpQpFormat;
  doc["N"] = p.dims.N;
  doc["nx"] = p.dims.nx;
  doc["nu"] = p.dims.nu;
  doc["x0"] = vector_json(p.x0);
  json stages = json::array();
  auto any_finite = [](const Eigen::VectorXd& v) { return v.array().isFinite().any(); };
  for (std::size_t k = 0; k < static_cast<std::size_t>(p.dims.N); ++k) {
    json st;
    st["A"] = matrix_json(p.A[k]);
    st["B"] = matrix_json(p.B[k]);
    st["b"] = vector_json(p.b[k]);
    st["Q"] = matrix_json(p.Q[k]);
    st["S"] = matrix_json(p.S[k]);
    st["R"] = matrix_json(p.R[k]);
    st["q"] = vector_json(p.q[k]);
    st["r"] = vector_json(p.r[k]);
    if (any_finite(p.lbu[k])) st["lbu"] = bound_json(p.lbu[k]);
    if (any_finite(p.ubu[k])) st["ubu"] = bound_json(p.ubu[k]);
    if (k > 0 && any_finite(p.lbx[k])) st["lbx"] = bound_json(p.lbx[k]);
    if (k > 0 && any_finite(p.ubx[k])) st["ubx"] = bound_json(p.ubx[k]);
    if (p.dims.ng > 0) {
      st["C"] = matrix_json(p.C[k]);
      st["D"] = matrix_json(p.D[k]);
      st["lg"] = bound_json(p.lg[k]);
      st["ug"] = bound_json(p.ug[k]);
    }
    stages.push_back(std::move(st));
  }
  doc["stages"] = std::move(stages);
  const auto N = static_cast<std::size_t>(p.dims.N);
  json t;
  t["Q"] = matrix_json(p.Q[N]);
  t["q"] = vector_json(p.q[N]);
  if (any_finite(p.lbx[N])) t["lbx"] = bound_json(p.lbx[N]);
  if (any_finite(p.ubx[N])) t["ubx"] = bound_json(p.ubx[N]);
  if (p.dims.ng_terminal > 0) {
    t["C"] = matrix_json(p.C[N]);
    t["lg"] = bound_json(p.lg[N]);
    t["ug"] = bound_json(p.ug[N]);
  }
  doc["terminal"] = std::move(t);
  return doc;
}

void write_ocp_qp(const OcpQp& problem, const std::filesystem::path& file) {
  files::write_file_atomically(file, to_json(problem).dump(1) + '\n');
}

json solution_to_json(const OcpQp& problem, const OcpQpSolution& s, const FmpcInfo& info) {
  json j;
  j["status"] = std::string(to_string(info.status));
  if (!info.detail.empty()) j["detail"] = std::string(info.detail);
  j["iterations"] = info.iterations;
  const bool ok = has_solution(info.status);
  j["objective"] = ok ? json(info.objective) : json(nullptr);
  json u = json::array(), x = json::array();
  if (ok) {
    for (const auto& v : s.u) u.push_back(vector_json(v));
    for (const auto& v : s.x) x.push_back(vector_json(v));
  }
  j["u"] = std::move(u);
  j["x"] = std::move(x);
  j["max_bound_violation"] = ok ? json(max_bound_violation(problem, s)) : json(nullptr);
  j["primal_residual"] = ok ? json(info.primal_residual) : json(nullptr);
  j["dual_residual"] = ok ? json(info.dual_residual) : json(nullptr);
  j["duality_gap"] = ok ? json(info.duality_gap) : json(nullptr);
  j["relative_primal_residual"] = ok ? json(info.relative_primal_residual) : json(nullptr);
  j["relative_dual_residual"] = ok ? json(info.relative_dual_residual) : json(nullptr);
  j["relative_duality_gap"] = ok ? json(info.relative_duality_gap) : json(nullptr);
  return j;
}

}  // namespace semiactive::ocp_qp_io
