// Per-pass GPU time. EXT_disjoint_timer_query (or desktop GL's core timer query) where the
// context has it; otherwise CPU time around glFinish, which includes the driver's queueing
// and is reported as such ("cpu-finish").
#pragma once

#include <string>
#include <vector>

#include "gl/capabilities.hpp"
#include "gl/objects.hpp"

namespace skin {

struct PassTiming {
  std::string pass;  // "shadow", "irradiance", "blur", "final", ...
  double ms = 0.0;
};

class PassTimer {
 public:
  explicit PassTimer(const GlCapabilities& caps);
  const char* method() const { return gpu_ ? "gpu-timer-query" : "cpu-finish"; }

  void begin(const std::string& pass);
  void end();
  // Waits for the frame's queries; returns the timings in execution order. When the GPU
  // reports a disjoint event the frame's GPU times are invalid and CPU times are returned.
  std::vector<PassTiming> collect();
  bool lastFrameDisjoint() const { return disjoint_; }

 private:
  struct Open {
    std::string pass;
    QueryName query;
    double cpu_start_ms = 0.0;
    double cpu_ms = 0.0;
  };
  bool gpu_;
  bool check_disjoint_;
  bool disjoint_ = false;
  std::vector<Open> frame_;
  std::vector<QueryName> pool_;
};

double nowMs();

}  // namespace skin
