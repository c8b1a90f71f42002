#include "selftest/junit_report.hpp"

#include <cstdio>

#include "selftest/selftest_run.hpp"

namespace skin {
namespace {

std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        // Control characters other than tab and newline are not allowed in XML 1.0.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') {
          out += ' ';
        } else {
          out += c;
        }
    }
  }
  return out;
}

std::string seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", s);
  return text;
}

}  // namespace

std::string junitXml(const JunitSuite& suite, const std::vector<CheckResult>& checks) {
  const SelftestCounts counts = countResults(checks);
  double total_s = 0.0;
  for (const CheckResult& c : checks) total_s += c.seconds;
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  xml += "<testsuites tests=\"" + std::to_string(checks.size()) + "\" failures=\"" +
         std::to_string(counts.failed) + "\" errors=\"0\" time=\"" + seconds(total_s) + "\">\n";
  xml += "  <testsuite name=\"" + escaped(suite.name) + "\" tests=\"" +
         std::to_string(checks.size()) + "\" failures=\"" + std::to_string(counts.failed) +
         "\" errors=\"0\" skipped=\"0\" time=\"" + seconds(total_s) + "\"";
  if (!suite.hostname.empty()) xml += " hostname=\"" + escaped(suite.hostname) + "\"";
  xml += ">\n";
  if (!suite.properties.empty()) {
    xml += "    <properties>\n";
    for (const auto& [name, value] : suite.properties) {
      xml += "      <property name=\"" + escaped(name) + "\" value=\"" + escaped(value) + "\"/>\n";
    }
    xml += "    </properties>\n";
  }
  for (const CheckResult& c : checks) {
    xml += "    <testcase classname=\"" + escaped(suite.name) + "\" name=\"" + escaped(c.name) +
           "\" time=\"" + seconds(c.seconds) + "\"";
    if (c.passed()) {
      xml += "/>\n";
      continue;
    }
    xml += ">\n      <failure type=\"tolerance\" message=\"" + escaped(checkLine(c)) + "\"/>\n";
    xml += "    </testcase>\n";
  }
  xml += "  </testsuite>\n</testsuites>\n";
  return xml;
}

}  // namespace skin
