// SPDX-License-Identifier: MIT
#include "bdd/sim/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace bdd::sim {
namespace {

constexpr double width = 720, height = 480, left = 80, right = 30, top = 50, bottom = 70;

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

std::string tick_label(double v) {
  char buf[32];
  if (v != 0 && (std::fabs(v) >= 1e5 || std::fabs(v) < 1e-3)) {
    std::snprintf(buf, sizeof buf, "%.0e", v);
  } else {
    std::snprintf(buf, sizeof buf, "%g", v);
  }
  return buf;
}

// "Nice" linear ticks: steps of 1, 2 or 5 times a power of ten, about five of them.
std::vector<double> linear_ticks(double lo, double hi) {
  std::vector<double> ticks;
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / mag < 1.5 ? mag : raw / mag < 3.5 ? 2 * mag : raw / mag < 7.5 ? 5 * mag : 10 * mag;
  // The ticks are the accumulated sums t += step, as drawn in every figure so far (an integer counter
  // would round them differently and change the SVGs); at most a dozen steps, so the drift is nil.
  for (double t = std::ceil(lo / step) * step; t <= hi + step * 1e-9; t += step)  // NOLINT(cert-flp30-c)
    ticks.push_back(std::fabs(t) < step * 1e-9 ? 0 : t);
  return ticks;
}
std::vector<double> log_ticks(double lo, double hi) {
  std::vector<double> ticks;
  const int a = static_cast<int>(std::floor(std::log10(lo))), b = static_cast<int>(std::ceil(std::log10(hi)));
  const bool dense = b - a <= 2;
  for (int k = a; k <= b; ++k) {
    for (double m : dense ? std::vector<double>{1, 2, 5} : std::vector<double>{1}) {
      const double t = m * std::pow(10.0, k);
      if (t >= lo * (1 - 1e-9) && t <= hi * (1 + 1e-9)) ticks.push_back(t);
    }
  }
  return ticks;
}

struct axis {
  double lo, hi;
  bool log;
  double pixel_lo, pixel_hi;
  double map(double v) const {
    const double f = log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) : (v - lo) / (hi - lo);
    return pixel_lo + f * (pixel_hi - pixel_lo);
  }
};

void range_of(const std::vector<series>& lines, bool x, bool log, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  for (const auto& s : lines) {
    for (double v : x ? s.x : s.y) {
      if (!std::isfinite(v) || (log && v <= 0)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!std::isfinite(lo)) lo = log ? 1 : 0, hi = log ? 10 : 1;
  if (hi == lo) {
    if (log)
      lo /= 2, hi *= 2;
    else
      lo -= 0.5, hi += 0.5;
  }
  if (log) {
    lo = std::pow(10.0, std::floor(std::log10(lo) * 10) / 10);
    hi = std::pow(10.0, std::ceil(std::log10(hi) * 10) / 10);
  } else {
    const double pad = 0.05 * (hi - lo);
    hi += pad;
    lo = lo >= 0 && lo - pad < 0 ? 0 : lo - pad;
  }
}

void header(std::ostringstream& o, const std::string& title) {
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height << "\" viewBox=\"0 0 "
    << width << ' ' << height << "\" font-family=\"Helvetica, Arial, sans-serif\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << width / 2 << "\" y=\"28\" text-anchor=\"middle\" font-size=\"16\">" << escape(title)
    << "</text>\n";
}
void axis_labels(std::ostringstream& o, const std::string& x_label, const std::string& y_label, double plot_right) {
  o << "<text x=\"" << (left + plot_right) / 2 << "\" y=\"" << height - 20
    << "\" text-anchor=\"middle\" font-size=\"13\">" << escape(x_label) << "</text>\n";
  o << "<text transform=\"translate(20," << (top + height - bottom) / 2
    << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"13\">" << escape(y_label) << "</text>\n";
}

// red (low) - white - blue (high), as in the paper's heatmap
std::string colour(double f) {
  f = std::clamp(f, 0.0, 1.0);
  const double lo[3] = {178, 24, 43}, mid[3] = {247, 247, 247}, hi[3] = {33, 102, 172};
  double c[3];
  for (int k = 0; k < 3; ++k)
    c[k] = f < 0.5 ? lo[k] + (mid[k] - lo[k]) * f * 2 : mid[k] + (hi[k] - mid[k]) * (f - 0.5) * 2;
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(c[0]), static_cast<int>(c[1]),
                static_cast<int>(c[2]));
  return buf;
}

}  // namespace

std::string render_svg(const line_chart& chart) {
  std::ostringstream o;
  header(o, chart.title);
  double xlo, xhi, ylo, yhi;
  range_of(chart.lines, true, chart.log_x, xlo, xhi);
  range_of(chart.lines, false, chart.log_y, ylo, yhi);
  const axis ax{xlo, xhi, chart.log_x, left, width - right};
  const axis ay{ylo, yhi, chart.log_y, height - bottom, top};
  o << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << width - left - right << "\" height=\""
    << height - top - bottom << "\" fill=\"none\" stroke=\"#333\"/>\n";
  for (double t : chart.log_x ? log_ticks(xlo, xhi) : linear_ticks(xlo, xhi)) {
    const double px = ax.map(t);
    o << "<line x1=\"" << fmt(px) << "\" y1=\"" << height - bottom << "\" x2=\"" << fmt(px) << "\" y2=\"" << top
      << "\" stroke=\"#ddd\"/><text x=\"" << fmt(px) << "\" y=\"" << height - bottom + 18
      << "\" text-anchor=\"middle\" font-size=\"11\">" << tick_label(t) << "</text>\n";
  }
  for (double t : chart.log_y ? log_ticks(ylo, yhi) : linear_ticks(ylo, yhi)) {
    const double py = ay.map(t);
    o << "<line x1=\"" << left << "\" y1=\"" << fmt(py) << "\" x2=\"" << width - right << "\" y2=\"" << fmt(py)
      << "\" stroke=\"#ddd\"/><text x=\"" << left - 6 << "\" y=\"" << fmt(py + 4)
      << "\" text-anchor=\"end\" font-size=\"11\">" << tick_label(t) << "</text>\n";
  }
  for (const band& b : chart.bands) {
    // Along `high`, back along `low`; points not drawable on the axes are left out.
    if (b.low.size() != b.x.size() || b.high.size() != b.x.size()) continue;
    const auto drawable = [&](std::size_t i, double y) {
      return std::isfinite(b.x[i]) && std::isfinite(y) && !(chart.log_x && b.x[i] <= 0) && !(chart.log_y && y <= 0);
    };
    std::ostringstream outline;
    std::size_t drawn = 0;
    for (std::size_t i = 0; i < b.x.size(); ++i) {
      if (drawable(i, b.high[i]))
        outline << (drawn++ ? " L" : "M") << fmt(ax.map(b.x[i])) << ' ' << fmt(ay.map(b.high[i]));
    }
    for (std::size_t i = b.x.size(); i-- > 0;) {
      if (drawable(i, b.low[i]))
        outline << (drawn++ ? " L" : "M") << fmt(ax.map(b.x[i])) << ' ' << fmt(ay.map(b.low[i]));
    }
    if (drawn > 2) o << "<path d=\"" << outline.str() << " Z\" fill=\"" << b.color << "\" fill-opacity=\"0.15\"/>\n";
  }
  double legend_y = top + 16;
  for (const auto& s : chart.lines) {
    std::ostringstream path;
    bool pen = false;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (chart.log_x && s.x[i] <= 0) ||
          (chart.log_y && s.y[i] <= 0)) {
        pen = false;
        continue;
      }
      const double px = ax.map(s.x[i]), py = ay.map(s.y[i]);
      if (s.markers) {
        o << "<circle cx=\"" << fmt(px) << "\" cy=\"" << fmt(py) << "\" r=\"3\" fill=\"" << s.color << "\"/>\n";
      } else {
        path << (pen ? " L" : " M") << fmt(px) << ' ' << fmt(py);
        pen = true;
      }
    }
    if (!s.markers) {
      o << "<path d=\"" << path.str() << "\" fill=\"none\" stroke=\"" << s.color << "\" stroke-width=\"2\""
        << (s.dashed ? " stroke-dasharray=\"6,4\"" : "") << "/>\n";
    }
    o << "<line x1=\"" << width - right - 210 << "\" y1=\"" << legend_y << "\" x2=\"" << width - right - 185
      << "\" y2=\"" << legend_y << "\" stroke=\"" << s.color << "\" stroke-width=\"2\""
      << (s.dashed ? " stroke-dasharray=\"6,4\"" : "") << "/><text x=\"" << width - right - 180 << "\" y=\""
      << legend_y + 4 << "\" font-size=\"11\">" << escape(s.label) << "</text>\n";
    legend_y += 16;
  }
  axis_labels(o, chart.x_label, chart.y_label, width - right);
  o << "</svg>\n";
  return o.str();
}

std::string render_svg(const heatmap_chart& chart) {
  std::ostringstream o;
  header(o, chart.title);
  const std::size_t rows = chart.y_values.size(), cols = chart.x_values.size();
  const double bar = 70;  // room for the colour bar
  const double plot_right = width - right - bar;
  const double cw = (plot_right - left) / static_cast<double>(std::max<std::size_t>(cols, 1));
  const double ch = (height - top - bottom) / static_cast<double>(std::max<std::size_t>(rows, 1));
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) {
      const double v = r < chart.values.size() && c < chart.values[r].size() ? chart.values[r][c] : NAN;
      const double x = left + static_cast<double>(c) * cw, y = height - bottom - static_cast<double>(r + 1) * ch;
      const double f = (v - chart.vmin) / (chart.vmax - chart.vmin);
      o << "<rect x=\"" << fmt(x) << "\" y=\"" << fmt(y) << "\" width=\"" << fmt(cw + 0.5) << "\" height=\""
        << fmt(ch + 0.5) << "\" fill=\"" << (std::isfinite(v) ? colour(f) : std::string("#999")) << "\"/>\n";
      if (chart.annotate && std::isfinite(v) && cols <= 20 && rows <= 20) {
        char buf[16];
        std::snprintf(buf, sizeof buf, "%.2f", v);
        o << "<text x=\"" << fmt(x + cw / 2) << "\" y=\"" << fmt(y + ch / 2 + 4)
          << "\" text-anchor=\"middle\" font-size=\"" << (cols > 12 ? 8 : 10) << "\" fill=\""
          << (f > 0.2 && f < 0.8 ? "#222" : "#fff") << "\">" << buf << "</text>\n";
      }
    }
  }
  // column/row coordinates -> pixel centres, piecewise linear between listed values
  auto place = [](const std::vector<double>& axis_values, double v, double origin, double step, double sign) {
    if (axis_values.empty()) return origin;
    if (axis_values.size() == 1 || v <= axis_values.front()) {
      return origin + sign * step * 0.5 +
             sign * step * (v - axis_values.front()) / (axis_values.size() > 1 ? axis_values[1] - axis_values[0] : 1.0);
    }
    for (std::size_t i = 0; i + 1 < axis_values.size(); ++i) {
      if (v <= axis_values[i + 1]) {
        const double f = (v - axis_values[i]) / (axis_values[i + 1] - axis_values[i]);
        return origin + sign * step * (static_cast<double>(i) + 0.5 + f);
      }
    }
    const std::size_t n = axis_values.size();
    return origin +
           sign * step *
               (static_cast<double>(n) - 0.5 + (v - axis_values[n - 1]) / (axis_values[n - 1] - axis_values[n - 2]));
  };
  for (std::size_t c = 0; c < cols; ++c) {
    o << "<text x=\"" << fmt(left + (static_cast<double>(c) + 0.5) * cw) << "\" y=\"" << height - bottom + 16
      << "\" text-anchor=\"middle\" font-size=\"10\">" << tick_label(chart.x_values[c]) << "</text>\n";
  }
  for (std::size_t r = 0; r < rows; ++r) {
    o << "<text x=\"" << left - 6 << "\" y=\"" << fmt(height - bottom - (static_cast<double>(r) + 0.5) * ch + 4)
      << "\" text-anchor=\"end\" font-size=\"10\">" << tick_label(chart.y_values[r]) << "</text>\n";
  }
  if (chart.overlay_x.size() >= 2) {
    std::ostringstream path;
    for (std::size_t i = 0; i < chart.overlay_x.size(); ++i) {
      const double px = place(chart.x_values, chart.overlay_x[i], left, cw, 1.0);
      const double py = place(chart.y_values, chart.overlay_y[i], height - bottom, ch, -1.0);
      path << (i ? " L" : "M") << fmt(std::clamp(px, left, plot_right)) << ' '
           << fmt(std::clamp(py, top, height - bottom));
    }
    o << "<path d=\"" << path.str()
      << "\" fill=\"none\" stroke=\"black\" stroke-width=\"2.5\" stroke-dasharray=\"7,4\"/>\n";
    o << "<text x=\"" << left + 6 << "\" y=\"" << top - 6 << "\" font-size=\"11\">- - " << escape(chart.overlay_label)
      << "</text>\n";
  }
  for (std::size_t i = 0; i < chart.marker_x.size() && i < chart.marker_y.size(); ++i) {
    o << "<circle cx=\"" << fmt(place(chart.x_values, chart.marker_x[i], left, cw, 1.0)) << "\" cy=\""
      << fmt(place(chart.y_values, chart.marker_y[i], height - bottom, ch, -1.0)) << "\" r=\"3.5\" fill=\"black\"/>\n";
  }
  // colour bar
  const double bx = plot_right + 20, bw = 16;
  for (int k = 0; k < 50; ++k) {
    const double f = (k + 0.5) / 50.0;
    const double y = height - bottom - (k + 1) * (height - top - bottom) / 50.0;
    o << "<rect x=\"" << bx << "\" y=\"" << fmt(y) << "\" width=\"" << bw << "\" height=\""
      << fmt((height - top - bottom) / 50.0 + 0.5) << "\" fill=\"" << colour(f) << "\"/>\n";
  }
  for (double t : linear_ticks(chart.vmin, chart.vmax)) {
    const double y = height - bottom - (t - chart.vmin) / (chart.vmax - chart.vmin) * (height - top - bottom);
    o << "<text x=\"" << bx + bw + 4 << "\" y=\"" << fmt(y + 4) << "\" font-size=\"10\">" << tick_label(t)
      << "</text>\n";
  }
  o << "<text transform=\"translate(" << width - 8 << "," << (top + height - bottom) / 2
    << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"11\">" << escape(chart.colorbar_label) << "</text>\n";
  axis_labels(o, chart.x_label, chart.y_label, plot_right);
  o << "</svg>\n";
  return o.str();
}

}  // namespace bdd::sim
