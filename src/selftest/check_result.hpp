// One known-answer check of `skinrender selftest`: what was measured, the bound it must meet,
// and the line a board integrator reads.
#pragma once

#include <string>

namespace skin {

// How the error must relate to the tolerance: the tests the tolerances come from use both.
enum class Bound { kBelow, kAtMost };  // error < tolerance, error <= tolerance

struct CheckResult {
  std::string name;  // "lambert-sphere", one word, stable (JUnit testcase names)
  double error = 0.0;
  double tolerance = 0.0;
  Bound bound = Bound::kAtMost;
  std::string unit;    // what error and tolerance are measured in, e.g. "relative L2"
  std::string detail;  // what ran, e.g. "light map RGBA16F (selected)"; may be empty
  double seconds = 0.0;
  // A NaN error (nothing measured) never passes.
  bool passed() const;
};

// The check judged: `error` against `tolerance` under `bound`.
CheckResult judged(std::string name, double error, double tolerance, Bound bound, std::string unit,
                   std::string detail = {});

// "PASS lambert-sphere error=0.00312 tolerance=0.01 [relative L2] (error must be below the
// tolerance; ...detail)".
std::string checkLine(const CheckResult& check);

}  // namespace skin
