// skinrender: real-time texture-space skin rendering on headless GLES 3 (EGL or OSMesa).
#include <CLI/CLI.hpp>

#include <iostream>

#include "app/bench_command.hpp"
#include "app/cli_common.hpp"
#include "app/kiosk_command.hpp"
#include "app/reference_command.hpp"
#include "app/render_command.hpp"
#include "app/selftest_command.hpp"
#include "config/board_catalog.hpp"
#include "config/board_config.hpp"
#include "control/quality_switch.hpp"
#include "platform/gpio/line_source.hpp"
#include "setup/gpio_check.hpp"

namespace {

// Every board `--board NAME` can name, with the file (or "built in") it comes from and the
// copies it shadows; a board file that does not parse is the one-line error and exit code 2.
int listBoards() {
  std::vector<skin::FoundBoard> found;
  try {
    found = skin::findAllBoards(skin::boardSearchDirs());
  } catch (const skin::ConfigError& e) {
    std::cerr << "skinrender: " << e.what() << "\n";
    return 2;
  }
  for (const skin::FoundBoard& entry : found) {
    const skin::BoardConfig& board = entry.board;
    std::cout << board.name << ": " << board.description << "\n  from " << entry.origin;
    for (const std::string& hidden : entry.shadowed) std::cout << " (shadows " << hidden << ")";
    std::cout << "\n";
    for (const skin::QualityPreset& p : board.presets) {
      std::cout << "  " << p.name << (p.name == board.default_preset ? " (default)" : "")
                << ": light map " << p.light_map_size << ", " << p.blur_passes << " blur passes x "
                << p.poisson_taps << " taps, shadow map " << p.shadow_map_size << ", dilation "
                << (p.dilation ? "on" : "off") << ", hair shadows "
                << (p.hair_shadows ? "on" : "off") << "\n";
    }
  }
  return 0;
}

int gpioCheck(const std::string& board_name) {
  try {
    const skin::BoardConfig board = skin::resolveBoardConfig(board_name);
    std::cout << "gpio backend: " << skin::gpioBackendName() << "\n"
              << skin::describeSwitchNow(board) << "\n";
    return 0;
  } catch (const skin::ConfigError& e) {
    std::cerr << "skinrender: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "skinrender: texture-space diffusion skin rendering (Gosselin, Sander & Mitchell "
      "2004) on a headless OpenGL ES 3 context"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Print the help of every subcommand");

  skin::RenderOptions render_options;
  CLI::App* render =
      app.add_subcommand("render", "Render a scene to a PNG (default: the built-in head)");
  skin::addRenderOptions(*render, &render_options);

  CLI::App* boards = app.add_subcommand("boards", "List the shipped board configs and presets");

  std::string check_board = "generic-mesa";
  CLI::App* gpio_check =
      app.add_subcommand("gpio-check", "Read the board's quality switch now (wiring check)");
  skin::addBoardOption(*gpio_check, &check_board);

  skin::ReferenceCommandOptions reference_options;
  CLI::App* reference = app.add_subcommand(
      "reference", "Render the CPU ground truth (ray-cast shadows, surface diffusion) to a PNG");
  skin::addReferenceOptions(*reference, &reference_options);

  skin::BenchCommandOptions bench_options;
  CLI::App* bench = app.add_subcommand(
      "bench", "Sweep the settings: frame time and error against the reference, Pareto front");
  skin::addBenchOptions(*bench, &bench_options);

  skin::KioskOptions kiosk_options;
  CLI::App* kiosk = app.add_subcommand(
      "kiosk",
      "Render forever on a board (display or headless), until SIGINT/SIGTERM; SIGHUP re-reads "
      "the board config");
  skin::addKioskOptions(*kiosk, &kiosk_options);

  skin::SelftestOptions selftest_options;
  CLI::App* selftest = app.add_subcommand(
      "selftest",
      "Smoke test for a board image: render known-answer scenes and check them (exit 0: all "
      "pass, 1: a check failed)");
  skin::addSelftestOptions(*selftest, &selftest_options);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line naming the option, and the documented exit code for bad input.
    std::cerr << "skinrender: " << e.what() << " (see skinrender --help-all)\n";
    return 2;
  }
  if (render->parsed()) return skin::runRender(render_options);
  if (boards->parsed()) return listBoards();
  if (reference->parsed()) return skin::runReferenceCommand(reference_options);
  if (bench->parsed()) return skin::runBenchCommand(bench_options);
  if (gpio_check->parsed()) return gpioCheck(check_board);
  if (kiosk->parsed()) return skin::runKioskCommand(kiosk_options);
  if (selftest->parsed()) return skin::runSelftestCommand(selftest_options);
  return 2;
}
