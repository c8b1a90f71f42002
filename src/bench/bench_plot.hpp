// The trade picture of a bench run: median frame time (x, log scale when the times span more
// than a decade) against PSNR over the head's pixels (y), every configuration a dot, the Pareto
// front joined by a line, presets and baselines labelled.
#pragma once

#include <string>

#include "bench/bench_sweep.hpp"
#include "bench/plot_canvas.hpp"

namespace skin {

PlotCanvas drawBenchPlot(const BenchReport& report, int width = 1000, int height = 640);
// Throws std::runtime_error naming the file when it cannot be written.
void writeBenchPlot(const std::string& path, const BenchReport& report);

}  // namespace skin
