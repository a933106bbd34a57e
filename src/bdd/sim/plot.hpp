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

struct line_chart {
  std::string title, x_label, y_label;
  bool log_x = false, log_y = false;
  std::vector<series> lines;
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

/// Writes text to a file; false with a message on failure.
bool write_text_file(const std::string& path, const std::string& text, std::string& error);

/// A run's output files, all or nothing: add() writes each one's text to a temporary beside it,
/// commit() then moves every temporary into place. A failure in any add(), or a target that add() or
/// commit() finds it cannot replace (anything but a regular file or a symbolic link: a directory, a
/// device node, a FIFO, a socket), leaves every target as it was; so does a batch destroyed without
/// commit() (an error later in the run), which removes its temporaries.
class output_batch {
 public:
  output_batch() = default;
  output_batch(const output_batch&) = delete;
  output_batch& operator=(const output_batch&) = delete;
  ~output_batch() { discard(); }
  bool add(const std::string& path, const std::string& text, std::string& error);
  bool commit(std::string& error);
  void discard();
  /// The targets committed so far, in the order added.
  const std::vector<std::string>& committed() const { return committed_; }

 private:
  struct pending {
    std::string path, temporary;
  };
  std::vector<pending> pending_;
  std::vector<std::string> committed_;
};

}  // namespace bdd::sim

#endif  // BDD_SIM_PLOT_HPP
