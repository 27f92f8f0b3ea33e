#pragma once
// Small line and scatter charts as inline SVG, for reports that must view offline.
#include <string>
#include <utility>
#include <vector>

namespace ldvrig::rig {

struct ChartSeries {
  std::string name, color;
  std::vector<std::pair<double, double>> points;
  bool line = true;  // else markers
};  // a series without a name has no legend entry

// Text for HTML or SVG: <, >, & and " as entities.
std::string markup_escape(const std::string& s);

std::string svg_chart(const std::string& title, const std::string& x_label, const std::string& y_label,
                      const std::vector<ChartSeries>& series);

}  // namespace ldvrig::rig
