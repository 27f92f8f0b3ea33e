#include "ldvrig/rig/records/svg_chart.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace ldvrig::rig {

namespace {

constexpr double kW = 640, kH = 300, kLeft = 70, kRight = 20, kTop = 30, kBottom = 45;

// Round tick step for a span: 1, 2 or 5 times a power of ten, about five ticks.
double tick_step(double span) {
  const double raw = span / 5.0, p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

}  // namespace

std::string markup_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string svg_chart(const std::string& title, const std::string& x_label, const std::string& y_label,
                      const std::vector<ChartSeries>& series) {
  double x0 = std::numeric_limits<double>::max(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const ChartSeries& s : series)
    for (const auto& [x, y] : s.points) {
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
  if (x0 > x1) return "<p>(no data for " + markup_escape(title) + ")</p>";
  if (x1 - x0 < 1e-12) x1 = x0 + 1.0, x0 -= 1.0;
  if (y1 - y0 < 1e-12) y1 = y0 + 1e-6, y0 -= 1e-6;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  const auto px = [&](double x) { return kLeft + (x - x0) / (x1 - x0) * (kW - kLeft - kRight); };
  const auto py = [&](double y) { return kH - kBottom - (y - y0) / (y1 - y0) * (kH - kTop - kBottom); };
  std::string svg = fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {} {}\" class=\"chart\" role=\"img\">", kW, kH);
  svg += fmt::format("<text x=\"{}\" y=\"18\" class=\"title\">{}</text>", kLeft, markup_escape(title));
  for (const auto& [step, lo, hi, vertical] : {std::tuple{tick_step(x1 - x0), x0, x1, true}, std::tuple{tick_step(y1 - y0), y0, y1, false}}) {
    for (double v = std::ceil(lo / step) * step; v <= hi + 1e-12; v += step) {
      const std::string label = fmt::format("{:.6g}", std::abs(v) < step * 1e-6 ? 0.0 : v);
      if (vertical) {
        svg += fmt::format("<line x1=\"{0:.1f}\" x2=\"{0:.1f}\" y1=\"{1}\" y2=\"{2}\" class=\"grid\"/><text x=\"{0:.1f}\" y=\"{3}\" class=\"tick\" text-anchor=\"middle\">{4}</text>",
                           px(v), kTop, kH - kBottom, kH - kBottom + 15, label);
      } else {
        svg += fmt::format("<line x1=\"{1}\" x2=\"{2}\" y1=\"{0:.1f}\" y2=\"{0:.1f}\" class=\"grid\"/><text x=\"{3}\" y=\"{4:.1f}\" class=\"tick\" text-anchor=\"end\">{5}</text>",
                           py(v), kLeft, kW - kRight, kLeft - 5, py(v) + 4, label);
      }
    }
  }
  svg += fmt::format("<text x=\"{}\" y=\"{}\" class=\"label\" text-anchor=\"middle\">{}</text>", (kLeft + kW - kRight) / 2, kH - 8, markup_escape(x_label));
  svg += fmt::format("<text x=\"14\" y=\"{}\" class=\"label\" text-anchor=\"middle\" transform=\"rotate(-90 14 {})\">{}</text>",
                     (kTop + kH - kBottom) / 2, (kTop + kH - kBottom) / 2, markup_escape(y_label));
  double legend_x = kLeft + 10;
  for (const ChartSeries& s : series) {
    if (s.line) {
      std::string d;
      for (const auto& [x, y] : s.points) d += fmt::format("{}{:.1f},{:.1f}", d.empty() ? "M" : " L", px(x), py(y));
      svg += fmt::format("<path d=\"{}\" stroke=\"{}\" fill=\"none\" stroke-width=\"1.5\"/>", d, s.color);
    } else {
      for (const auto& [x, y] : s.points) svg += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3\" fill=\"{}\"/>", px(x), py(y), s.color);
    }
    if (s.name.empty()) continue;  // a second line of a pair (a lower limit): one legend entry is enough
    svg += fmt::format("<rect x=\"{:.0f}\" y=\"{}\" width=\"10\" height=\"10\" fill=\"{}\"/><text x=\"{:.0f}\" y=\"{}\" class=\"tick\">{}</text>",
                       legend_x, kTop + 2, s.color, legend_x + 14, kTop + 11, markup_escape(s.name));
    legend_x += 24 + 7.0 * static_cast<double>(s.name.size());
  }
  return svg + "</svg>";
}

}  // namespace ldvrig::rig
