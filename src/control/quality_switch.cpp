#include "control/quality_switch.hpp"

#include <algorithm>
#include <sstream>

namespace skin {

namespace {

std::string wiringSummary(const QualitySwitchWiring& w) {
  std::ostringstream out;
  out << "chip " << (w.chip.empty() ? "(found by line name)" : "'" + w.chip + "'") << ", line"
      << (w.lines.size() > 1 ? "s " : " ");
  for (size_t i = 0; i < w.lines.size(); ++i) {
    out << (i ? " + " : "") << w.lines[i].describe() << " (bit " << i << ")";
  }
  out << ", " << (w.active_low ? "active-low" : "active-high") << ", bias " << gpioBiasName(w.bias)
      << ", debounce " << w.debounce_ms << " ms";
  return out.str();
}

std::string bits(unsigned levels, size_t n) {
  std::string s;
  for (size_t i = n; i-- > 0;) s += (levels >> i) & 1u ? '1' : '0';
  return s;
}

GpioLineBias lineBiasOf(GpioBias bias) {
  switch (bias) {
    case GpioBias::kAsIs:
      return GpioLineBias::kAsIs;
    case GpioBias::kDisabled:
      return GpioLineBias::kDisabled;
    case GpioBias::kPullUp:
      return GpioLineBias::kPullUp;
    case GpioBias::kPullDown:
      return GpioLineBias::kPullDown;
  }
  return GpioLineBias::kAsIs;
}

}  // namespace

GpioLineRequest lineRequestFor(const QualitySwitchWiring& wiring) {
  GpioLineRequest request;
  request.chip = wiring.chip;
  request.active_low = wiring.active_low;
  request.bias = lineBiasOf(wiring.bias);
  for (const GpioLineRef& ref : wiring.lines) {
    GpioLineId id;
    id.by_name = ref.by_name;
    id.offset = ref.offset;
    id.name = ref.name;
    request.lines.push_back(id);
  }
  return request;
}

void ReopenBackoff::start(int64_t now_ns) {
  delay_ns_ = kFirstDelayNs;
  next_try_ns_ = now_ns + delay_ns_;
}

void ReopenBackoff::failed(int64_t now_ns) {
  delay_ns_ = std::min(2 * delay_ns_, kMaxDelayNs);
  next_try_ns_ = now_ns + delay_ns_;
}

QualitySwitch::QualitySwitch(const BoardConfig& board, std::unique_ptr<GpioLineSource> source,
                             int64_t now_ns)
    : wiring_(board.quality_switch),
      default_preset_(board.default_preset),
      source_(std::move(source)),
      debouncer_(static_cast<unsigned>(board.quality_switch.lines.size()),
                 int64_t{board.quality_switch.debounce_ms} * 1000000),
      current_preset_(board.default_preset) {
  if (!wiring_.enabled || !source_) return;
  std::string error;
  unsigned levels = 0;
  if (!openAndRead(&levels, &error)) {
    beginOutage(error, "staying on the board's default preset", now_ns);
    return;
  }
  debouncer_.reset(levels, now_ns);
  current_preset_ = wiring_.positions.at(debouncer_.levels());
  active_ = true;
}

bool QualitySwitch::openAndRead(unsigned* levels, std::string* error) {
  if (source_->open(lineRequestFor(wiring_), error) && source_->readLevels(levels, error)) {
    return true;
  }
  source_->close();  // a half-open request must not hold the line until the next try
  return false;
}

void QualitySwitch::beginOutage(const std::string& what, const char* consequence, int64_t now_ns) {
  active_ = false;
  ++counts_.outages;
  counts_.lost_now = true;
  attempts_this_outage_ = 0;
  last_error_ = what;
  backoff_.start(now_ns);
  source_->close();  // releases the lines and the chip now, not at the next try
  warnings_.push_back("quality switch: " + what + "; " + consequence + " '" + current_preset_ +
                      "' and trying the lines again after 0.5 s, doubling to 8 s");
}

std::optional<std::string> QualitySwitch::tryReopen(int64_t now_ns) {
  ++counts_.reopen_attempts;
  ++attempts_this_outage_;
  std::string error;
  unsigned levels = 0;
  if (!openAndRead(&levels, &error)) {
    last_error_ = error;
    backoff_.failed(now_ns);
    return std::nullopt;
  }
  ++counts_.reopens;
  counts_.lost_now = false;
  active_ = true;
  debouncer_.reset(levels, now_ns);
  // The switch may have been moved while its lines were away: the position read now counts.
  const std::string& selected = wiring_.positions.at(debouncer_.levels());
  warnings_.push_back(
      "quality switch: lines re-opened after " + std::to_string(attempts_this_outage_) +
      (attempts_this_outage_ == 1 ? " try" : " tries") + " (outage " +
      std::to_string(counts_.outages) + "); reads " +
      bits(debouncer_.levels(), wiring_.lines.size()) + ", preset '" + selected + "'");
  if (selected == current_preset_) return std::nullopt;
  current_preset_ = selected;
  return current_preset_;
}

std::optional<std::string> QualitySwitch::pollPresetChange(int64_t now_ns) {
  if (counts_.lost_now) {
    if (!backoff_.due(now_ns)) return std::nullopt;
    return tryReopen(now_ns);
  }
  if (!active_) return std::nullopt;
  scratch_.clear();
  std::string error;
  if (!source_->readEvents(&scratch_, &error)) {
    beginOutage(error, "keeping preset", now_ns);
    return std::nullopt;
  }
  for (const EdgeEvent& e : scratch_) debouncer_.onEdge(e);
  const std::optional<unsigned> position = debouncer_.settledPosition(now_ns);
  if (!position || *position >= wiring_.positions.size()) return std::nullopt;
  const std::string& selected = wiring_.positions[*position];
  if (selected == current_preset_) return std::nullopt;
  current_preset_ = selected;
  return current_preset_;
}

std::vector<std::string> QualitySwitch::takeWarnings() {
  std::vector<std::string> out;
  out.swap(warnings_);
  return out;
}

std::string QualitySwitch::describe() const {
  if (!wiring_.enabled) return "no quality switch; preset '" + current_preset_ + "'";
  std::string line = "quality switch: " + wiringSummary(wiring_);
  if (counts_.lost_now) {
    return line + ": lost (" + last_error_ + "), trying again with back-off; preset '" +
           current_preset_ + "'";
  }
  if (!active_) return line + ": not in use; preset '" + current_preset_ + "'";
  return line + ": reads " + bits(debouncer_.levels(), wiring_.lines.size()) + ", preset '" +
         current_preset_ + "'";
}

std::string describeSwitchNow(const BoardConfig& board, std::unique_ptr<GpioLineSource> source) {
  std::ostringstream out;
  const QualitySwitchWiring& w = board.quality_switch;
  out << "board '" << board.name << "' (" << board.source << ")\n";
  if (!w.enabled) {
    out << "no quality switch (quality_switch is absent or has \"enabled\": false); preset is the "
           "default '"
        << board.default_preset << "'\n";
    return out.str();
  }
  out << "wiring: " << wiringSummary(w) << "\n";
  std::string error;
  unsigned levels = 0;
  if (!source->open(lineRequestFor(w), &error) || !source->readLevels(&levels, &error)) {
    out << "cannot read the switch: " << error << "\n"
        << "skinrender would stay on the default preset '" << board.default_preset << "'\n";
    return out.str();
  }
  const std::vector<std::string> lines = source->describeLines();
  for (size_t i = 0; i < lines.size(); ++i) {
    out << "bit " << i << ": " << lines[i] << " reads " << ((levels >> i) & 1u)
        << (w.active_low ? " (logical: the physical level is inverted, active-low)" : "") << "\n";
  }
  out << "position " << levels << " (" << bits(levels, w.lines.size()) << ") selects preset '"
      << w.positions.at(levels) << "'\n";
  return out.str();
}

}  // namespace skin
