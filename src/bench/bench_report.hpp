// A bench run as people and tools read it: the terminal table and summary, CSV and JSON.
// Text only; the command decides where it goes.
#pragma once

#include <iosfwd>
#include <string>

#include "bench/bench_sweep.hpp"

namespace skin {

// `value` with `digits` decimals; "-" for NaN (a row without the measure), "inf"/"-inf".
std::string formatNumber(double value, int digits);

// One row per configuration, aligned for a terminal.
void printBenchTable(std::ostream& out, const BenchReport& report);
// The run's header (board, size, GL_RENDERER, reference), the table, the anchor's drift, the
// notes and the sweep's duration.
void printBenchSummary(std::ostream& out, const BenchReport& report);
// The temporal-stability section: per configuration and motion, per channel.
void printTemporalTable(std::ostream& out, const BenchReport& report);
std::string benchCsv(const BenchReport& report);
std::string benchJson(const BenchReport& report);

}  // namespace skin
