// SPDX-License-Identifier: MIT
// bdd/sim/plot.hpp -- SVG figures written by the harness itself: line charts (linear or log axes)
// and heatmaps with a colour bar. No plotting dependency.
#ifndef BDD_SIM_PLOT_HPP
#define BDD_SIM_PLOT_HPP

#include <string>
#include <vector>

namespace bdd::sim {

struct series {
  std::string label;
  std::vector<double> x, y;
  std::string color = "#1f77b4";
  bool dashed = false;
  bool markers = false;  ///< points instead of a line
};

/// A shaded band between two curves over the same x (e.g. a confidence interval), under the lines.
struct band {
  std::vector<double> x, low, high;
  std::string color = "#1f77b4";
};

struct line_chart {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  std::vector<series> lines;
  std::vector<band> bands;
};
std::string render_svg(const line_chart& chart);

struct heatmap_chart {
  std::string title, x_label, y_label, colorbar_label;
  std::vector<double> x_values, y_values;   ///< column and row coordinates (sorted ascending)
  std::vector<std::vector<double>> values;  ///< values[row][column], row = y index
  double vmin = 0.0, vmax = 1.0;
  bool annotate = true;  ///< print each cell's value
  /// Optional overlay in data coordinates (e.g. the fitted boundary), drawn as a dashed line.
  std::vector<double> overlay_x, overlay_y;
  std::string overlay_label;
  std::vector<double> marker_x, marker_y;  ///< optional points (e.g. the crossings)
};
std::string render_svg(const heatmap_chart& chart);

}  // namespace bdd::sim

#endif  // BDD_SIM_PLOT_HPP
