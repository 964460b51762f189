// SPDX-License-Identifier: MIT
#include "vibroimpact/design/design_check.hpp"

#include <atomic>
#include <chrono>
#include <new>
#include <string>

#include <fmt/format.h>

namespace vibroimpact {

void DesignCheckOptions::validate(const Case& c) const {
  vibroimpact::validate(c);
  vibroimpact::validate(solver);
  envelope.validate(c);
  limits.validate();
  if (check_startup) startup.validate(c);
  if (check_loads) loads.validate();
}

DesignCheckOptions DesignCheckOptions::with_solver_everywhere() const {
  DesignCheckOptions o = *this;
  o.envelope_check.search.regime.solver = solver;
  o.startup.solver = solver;
  o.loads.solver = solver;
  return o;
}

DesignCheck check_design(const Case& design, const DesignCheckOptions& options) {
  DesignCheckOptions o = options.with_solver_everywhere();
  o.startup.cancel = o.loads.cancel = o.envelope_check.search.cancel;
  o.validate(design);
  const auto wall0 = std::chrono::steady_clock::now();
  DesignCheck check;
  check.envelope = check_envelope(design, o.envelope, o.limits, o.envelope_check);
  // Stopped early (Ctrl-C, out of memory): what is finished is the result; nothing more runs.
  check.stopped = check.envelope.stopped;
  // Start-up and loads: out of memory or a cancel during their run ends the check there, the
  // envelope check kept (a part cut short is dropped, never judged).
  const std::atomic<bool>* cancel = o.envelope_check.search.cancel;
  const auto run_part = [&](const char* what, const auto& run) {
    if (!check.stopped.empty()) return;
    try {
      run();
    } catch (const std::bad_alloc&) {
      check.stopped = std::string("out of memory (std::bad_alloc) in the ") + what + " run";
    }
    if (check.stopped.empty() && cancel && cancel->load())
      check.stopped = std::string("interrupted (cancelled by the caller, e.g. Ctrl-C) in the ") + what + " run";
  };
  if (o.check_startup) run_part("start-up", [&] { check.startup = simulate_startup(design, o.startup); });
  if (!check.stopped.empty()) check.startup.reset();
  if (o.check_loads) run_part("shake-out load", [&] { check.loads = shake_out_loads(design, o.loads); });
  if (!check.stopped.empty()) check.loads.reset();
  check.verdict = make_verdict(check.envelope, check.startup ? &*check.startup : nullptr,
                               check.loads ? &*check.loads : nullptr, o.limits);
  if (!check.stopped.empty() && check.envelope.stopped.empty()) {
    // The envelope check is complete, a later part is not: no verdict without its evidence.
    const bool startup_missing = o.check_startup && !check.startup;
    const bool loads_missing = o.check_loads && !check.loads;
    const char* missing = startup_missing && loads_missing ? "the start-up and the shake-out loads"
                          : startup_missing               ? "the start-up"
                                                          : "the shake-out loads";
    check.verdict.safe = false;
    check.verdict.summary = fmt::format("INCOMPLETE: {}; all {} envelope points checked, {} of them fail; {} not judged",
                                        check.stopped, check.envelope.points.size(), check.envelope.failing_points,
                                        missing);
  }
  check.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return check;
}

}  // namespace vibroimpact
