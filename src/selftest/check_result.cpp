#include "selftest/check_result.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace skin {
namespace {

// Six significant digits, no trailing zeros: "0.00312", "20", "1.5e-07".
std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

}  // namespace

bool CheckResult::passed() const {
  if (!std::isfinite(error)) return false;
  return bound == Bound::kBelow ? error < tolerance : error <= tolerance;
}

CheckResult judged(std::string name, double error, double tolerance, Bound bound, std::string unit,
                   std::string detail) {
  CheckResult check;
  check.name = std::move(name);
  check.error = error;
  check.tolerance = tolerance;
  check.bound = bound;
  check.unit = std::move(unit);
  check.detail = std::move(detail);
  return check;
}

std::string checkLine(const CheckResult& check) {
  std::string line = check.passed() ? "PASS " : "FAIL ";
  line += check.name + " error=" + number(check.error) + " tolerance=" + number(check.tolerance) +
          " [" + check.unit + "]";
  std::string detail = check.bound == Bound::kBelow ? "error must be below the tolerance" : "";
  if (!check.detail.empty()) detail += (detail.empty() ? "" : "; ") + check.detail;
  if (!detail.empty()) line += " (" + detail + ")";
  return line;
}

}  // namespace skin
