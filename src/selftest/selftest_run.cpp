#include "selftest/selftest_run.hpp"

#include <chrono>

#include "selftest/selftest_checks.hpp"

namespace skin {

std::vector<CheckResult> runSelftestChecks(
    const GlCapabilities& caps, const RenderSettings& settings,
    const std::function<void(const CheckResult&)>& on_check) {
  using Clock = std::chrono::steady_clock;
  const std::vector<std::function<std::vector<CheckResult>()>> steps = {
      [&] { return std::vector<CheckResult>{checkLambertSphere(caps, settings)}; },
      [&] { return std::vector<CheckResult>{checkSlabShadowEdge(caps, settings)}; },
      [&] { return checkCulledAgainstUnculled(caps, settings); },
      [&] { return std::vector<CheckResult>{checkFarReuse(caps, settings)}; },
      [&] { return std::vector<CheckResult>{checkLightMapPath(caps, settings)}; },
  };
  std::vector<CheckResult> all;
  for (const auto& step : steps) {
    const Clock::time_point start = Clock::now();
    std::vector<CheckResult> results = step();
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    for (CheckResult& r : results) {
      r.seconds = seconds / static_cast<double>(results.size());
      if (on_check) on_check(r);
      all.push_back(std::move(r));
    }
  }
  return all;
}

SelftestCounts countResults(const std::vector<CheckResult>& checks) {
  SelftestCounts counts;
  for (const CheckResult& c : checks) (c.passed() ? counts.passed : counts.failed)++;
  return counts;
}

}  // namespace skin
