// `skinrender selftest`'s checks in order, on the current context: the smoke test a board image
// runs (issue 17, item 5).
#pragma once

#include <functional>
#include <vector>

#include "config/render_settings.hpp"
#include "gl/capabilities.hpp"
#include "selftest/check_result.hpp"

namespace skin {

// Runs every check of selftest_checks.hpp with `settings` (the board's preset, fitted to the
// context), handing each result to `on_check` as soon as it is known (so a slow driver shows
// progress), each with its wall time; returns them all.
std::vector<CheckResult> runSelftestChecks(const GlCapabilities& caps,
                                           const RenderSettings& settings,
                                           const std::function<void(const CheckResult&)>& on_check);

struct SelftestCounts {
  int passed = 0;
  int failed = 0;
};
SelftestCounts countResults(const std::vector<CheckResult>& checks);

}  // namespace skin
