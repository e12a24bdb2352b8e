#include "semiactive/io/qp_dump_recorder.hpp"

#include <cstdio>
#include <exception>
#include <filesystem>
#include <utility>

#include "semiactive/files/output_file.hpp"
#include "semiactive/ocp_qp_io/ocp_qp_json.hpp"

namespace semiactive::io {

QpDumpRecorder::QpDumpRecorder(std::unique_ptr<control::LpvMpc> law, QpDumpSettings settings)
    : law_(std::move(law)),
      settings_(std::move(settings)),
      captures_(law_->make_qp_captures(settings_.steps)) {
  law_->record_into(captures_);
}

QpDumpRecorder::~QpDumpRecorder() {
  try {
    write();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: QP dump failed: %s\n", std::string(name()).c_str(), e.what());
  }
}

void QpDumpRecorder::reset() {
  write();
  law_->reset();
}

void QpDumpRecorder::write() {
  for (control::QpCapture& c : captures_) {
    if (!c.captured) continue;
    const std::filesystem::path dir(settings_.directory);
    files::make_output_folder(dir, "dump_dir");
    char stem[64];
    std::snprintf(stem, sizeof stem, "%s-step-%06lld", std::string(name()).c_str(),
                  static_cast<long long>(c.step));
    ocp_qp_io::write_ocp_qp(c.qp, dir / (std::string(stem) + ".json"));
    files::write_file_atomically(dir / (std::string(stem) + ".solution.json"),
                                 ocp_qp_io::solution_to_json(c.qp, c.solution, c.info).dump(2) + '\n');
    c.captured = false;
  }
}

}  // namespace semiactive::io
