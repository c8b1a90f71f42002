#include "app/selftest_command.hpp"

#include <unistd.h>

#include <iostream>

#include "app/cli_common.hpp"
#include "base/atomic_file.hpp"
#include "selftest/junit_report.hpp"
#include "selftest/selftest_run.hpp"

namespace skin {
namespace {

std::string hostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return {};
  return name;
}

void writeJunit(const std::string& path, const JunitSuite& suite,
                const std::vector<CheckResult>& checks) {
  std::string error;
  if (!writeFileAtomically(path, junitXml(suite, checks), &error)) {
    throw BadOption("--junit " + path + ": " + error);
  }
}

int selftestCommand(const SelftestOptions& options) {
  SetupRequest request = options.setup;
  BoardSetup before = resolveBeforeContext(request);
  // The board's default preset unless --preset names one: a smoke test does not depend on how
  // the quality switch happens to be set (or wired) on the bench.
  if (request.quality.preset.empty()) request.quality.preset = before.board.default_preset;
  const HeadlessContext gl = openHeadlessContext(before.platform, options.verbose);
  ContextSetup setup = resolveForContext(std::move(before), request, gl.caps, nullptr);
  printWarnings(setup.warnings);
  checkSettingsFitContext(setup.settings, gl.caps);
  const std::string platform = gl.context->platformName();
  std::cout << "selftest: board " << setup.board.name << ", preset " << setup.quality.preset()
            << ", platform " << platform << ", GL_RENDERER " << gl.caps.renderer << "\n"
            << std::flush;

  const std::vector<CheckResult> checks =
      runSelftestChecks(gl.caps, setup.settings, [](const CheckResult& check) {
        std::cout << checkLine(check) << "\n" << std::flush;
      });
  const SelftestCounts counts = countResults(checks);
  std::cout << counts.passed << " passed, " << counts.failed << " failed\n" << std::flush;

  if (!options.junit.empty()) {
    JunitSuite suite;
    suite.hostname = hostName();
    suite.properties = {{"platform", platform},
                        {"gl_renderer", gl.caps.renderer},
                        {"gl_version", gl.caps.version},
                        {"board", setup.board.name},
                        {"preset", setup.quality.preset()}};
    writeJunit(options.junit, suite, checks);
  }
  return counts.failed == 0 ? 0 : 1;
}

}  // namespace

void addSelftestOptions(CLI::App& command, SelftestOptions* o) {
  addPlatformOption(command, &o->setup.platform);
  addBoardOption(command, &o->setup.board);
  command.add_option("--preset,--quality", o->setup.quality.preset,
                     "Quality preset of the board whose settings the checks render with "
                     "(default: the board's default preset; the GPIO switch is not read)");
  command.add_option("--junit", o->junit,
                     "Also write a JUnit XML report of the checks to FILE (atomically)");
  command.add_flag("-v,--verbose", o->verbose, "Say every platform fallback step tried");
}

int runSelftestCommand(const SelftestOptions& options) {
  return reportFailures([&] { return selftestCommand(options); });
}

}  // namespace skin
