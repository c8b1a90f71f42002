// The selftest's results as a JUnit XML report, the format CI systems (Jenkins, GitLab, GitHub
// test reporters) read: one <testsuite>, one <testcase> per check, a <failure> inside each that
// failed, whose message carries the measured error and the tolerance.
#pragma once

#include <string>
#include <vector>

#include "selftest/check_result.hpp"

namespace skin {

struct JunitSuite {
  std::string name = "skinrender.selftest";
  std::string hostname;  // empty: left out
  // <properties>: what ran (platform, GL_RENDERER, board, preset), name -> value in order.
  std::vector<std::pair<std::string, std::string>> properties;
};

// The whole document, UTF-8, XML-escaped.
std::string junitXml(const JunitSuite& suite, const std::vector<CheckResult>& checks);

}  // namespace skin
