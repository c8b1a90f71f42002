#include "gl/pass_timer.hpp"

#include <chrono>

#include "gl/texture.hpp"

namespace skin {

double nowMs() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double, std::milli>(clock::now().time_since_epoch()).count();
}

PassTimer::PassTimer(const GlCapabilities& caps)
    : gpu_(caps.timer_query), check_disjoint_(caps.timer_query_disjoint) {
  if (check_disjoint_) {
    GLint disjoint = 0;
    glGetIntegerv(GL_GPU_DISJOINT_EXT, &disjoint);  // clears the flag before the first frame
  }
  if (gpu_) {
    // llvmpipe answers the first time-elapsed query that has any work in it with the time
    // since the context began, whatever the query brackets. Spend that answer on a clear of a
    // 1x1 target that nobody reads.
    RenderTarget scratch(1, 1, formats::kRgba8, DepthAttachment::kNone, "timer warm-up");
    QueryName warm_up = genQuery();
    glBeginQuery(GL_TIME_ELAPSED_EXT, warm_up.get());
    scratch.bindForDrawing();
    glClear(GL_COLOR_BUFFER_BIT);
    glEndQuery(GL_TIME_ELAPSED_EXT);
    GLuint64 ignored = 0;
    glGetQueryObjectui64vEXT(warm_up.get(), GL_QUERY_RESULT, &ignored);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    pool_.push_back(std::move(warm_up));
  }
}

void PassTimer::begin(const std::string& pass) {
  Open open;
  open.pass = pass;
  if (gpu_) {
    if (pool_.empty()) {
      open.query = genQuery();
    } else {
      open.query = std::move(pool_.back());
      pool_.pop_back();
    }
    glBeginQuery(GL_TIME_ELAPSED_EXT, open.query.get());
  } else {
    glFinish();
  }
  open.cpu_start_ms = nowMs();
  frame_.push_back(std::move(open));
}

void PassTimer::end() {
  Open& open = frame_.back();
  if (gpu_) {
    glEndQuery(GL_TIME_ELAPSED_EXT);
  } else {
    glFinish();
  }
  open.cpu_ms = nowMs() - open.cpu_start_ms;
}

std::vector<PassTiming> PassTimer::collect() {
  std::vector<PassTiming> timings;
  disjoint_ = false;
  if (gpu_ && check_disjoint_) {
    GLint disjoint = 0;
    glGetIntegerv(GL_GPU_DISJOINT_EXT, &disjoint);
    disjoint_ = disjoint != 0;
  }
  for (Open& open : frame_) {
    double ms = open.cpu_ms;
    if (gpu_) {
      GLuint64 ns = 0;
      glGetQueryObjectui64vEXT(open.query.get(), GL_QUERY_RESULT, &ns);
      if (!disjoint_) ms = static_cast<double>(ns) * 1e-6;
      pool_.push_back(std::move(open.query));
    }
    timings.push_back({open.pass, ms});
  }
  frame_.clear();
  return timings;
}

}  // namespace skin
