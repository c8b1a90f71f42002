#include "setup/quality_selection.hpp"

#include <stdexcept>

#include "setup/bad_option.hpp"

namespace skin {

std::unique_ptr<GpioLineSource> qualitySwitchSourceFor(const BoardConfig& board,
                                                       const QualityRequest& request,
                                                       const SimulatedClock* script_clock) {
  if (!request.preset.empty()) return nullptr;
  if (request.gpio_script.empty()) {
    return board.quality_switch.enabled ? makeSystemLineSource() : nullptr;
  }
  if (!board.quality_switch.enabled) {
    throw BadOption("--gpio-script " + request.gpio_script + ": board " + board.name +
                    " has no quality switch wired");
  }
  try {
    return loadScriptedLineSource(request.gpio_script, script_clock);
  } catch (const std::invalid_argument& e) {
    throw BadOption(std::string("--gpio-script ") + e.what());
  }
}

QualitySelection::QualitySelection(const BoardConfig& board, const QualityRequest& request,
                                   std::unique_ptr<GpioLineSource> source,
                                   const SimulatedClock* script_clock)
    : script_clock_(request.gpio_script.empty() ? nullptr : script_clock) {
  if (!request.preset.empty()) {
    preset_ = board.preset(request.preset).name;
    quality_overrides_switch_ = board.quality_switch.enabled || !request.gpio_script.empty();
    return;
  }
  preset_ = board.default_preset;
  if (!source) return;
  switch_ = std::make_unique<QualitySwitch>(board, std::move(source), nowNs());
  preset_ = switch_->currentPreset();
}

std::int64_t QualitySelection::nowNs() const {
  return script_clock_ ? script_clock_->nowNs() : monotonicNowNs();
}

std::optional<std::string> QualitySelection::pollPresetChange() {
  if (!switch_) return std::nullopt;
  std::optional<std::string> change = switch_->pollPresetChange(nowNs());
  if (change) preset_ = *change;
  return change;
}

std::vector<std::string> QualitySelection::takeWarnings() {
  return switch_ ? switch_->takeWarnings() : std::vector<std::string>{};
}

QualitySelection openQualitySelection(const BoardConfig& board, const QualityRequest& request,
                                      const SimulatedClock* script_clock) {
  return QualitySelection(board, request, qualitySwitchSourceFor(board, request, script_clock),
                          script_clock);
}

}  // namespace skin
