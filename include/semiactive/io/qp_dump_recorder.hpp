#pragma once
/// The QP dumps of lpv-mpc and lpv-mpc-exact, recorded one layer above the law: with `dump_steps =
/// [10, 200]` and `dump_dir = "out"` in the law's table, the QP solved at those control steps (0 = first
/// compute() after construction or reset()) is copied by the law, in stage-wise form, into buffers this
/// recorder makes at set-up (control/qp_capture.hpp: no allocation and no I/O in compute()). The recorder
/// writes them as ocp-qp/1 files `<dir>/<name>-step-<k>.json`, with the solver's result in
/// `<dir>/<name>-step-<k>.solution.json`, each atomically (files/output_file.hpp), when a run ends: at
/// reset(), before the law forgets its steps, and in the destructor; never inside compute().
#include <memory>
#include <string_view>
#include <vector>

#include "semiactive/control/controller.hpp"
#include "semiactive/control/lpv_mpc.hpp"
#include "semiactive/control/qp_capture.hpp"
#include "semiactive/io/qp_dump_settings.hpp"

namespace semiactive::io {

/// The law with its QPs recorded: compute() is the law's, reset() and the destructor write what it
/// captured.
class QpDumpRecorder final : public control::Controller {
 public:
  /// Makes the buffers of `settings.steps` for `law`'s QP (allocates).
  QpDumpRecorder(std::unique_ptr<control::LpvMpc> law, QpDumpSettings settings);
  /// Writes what is pending; a failure is reported on stderr (a destructor cannot throw).
  ~QpDumpRecorder() override;
  QpDumpRecorder(const QpDumpRecorder&) = delete;
  QpDumpRecorder& operator=(const QpDumpRecorder&) = delete;

  std::string_view name() const override { return law_->name(); }
  /// Writes the pending QPs, then resets the law (its step count restarts at 0).
  void reset() override;
  /// The law's step; the law copies into the buffers (no allocation, no exception).
  control::DampingCommand compute(const control::ControllerInput& input) noexcept override {
    return law_->compute(input);
  }

  /// Writes the QPs captured and not yet written (allocates; throws std::runtime_error naming the file
  /// and the reason).
  void write();

  const control::LpvMpc& law() const noexcept { return *law_; }
  const QpDumpSettings& settings() const noexcept { return settings_; }

 private:
  std::unique_ptr<control::LpvMpc> law_;
  QpDumpSettings settings_;
  std::vector<control::QpCapture> captures_;
};

}  // namespace semiactive::io
