#include "ldvrig/rig/records/fleet_report.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "ldvrig/rig/files/whole_file.hpp"
#include "ldvrig/rig/records/svg_chart.hpp"

namespace ldvrig::rig {

namespace {

constexpr double kMovingRangeToSigma = 2.66;  // 3 / d2 (1.128): individuals chart limits from the average moving range
constexpr std::size_t kHistogramBins = 24;
const std::vector<std::string> kPalette{"#1f77b4", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};

std::string num(double v) { return fmt::format("{:.6g}", v); }
std::string opt(const std::optional<double>& v) { return v ? num(*v) : "-"; }
std::string pct(double v) { return fmt::format("{:.1f} %", 100.0 * v); }

std::map<std::string, std::string> station_colors(const std::vector<FleetRun>& runs) {
  std::map<std::string, std::string> colors;
  for (const FleetRun& r : runs) colors.try_emplace(r.run.info.station_id, "");
  std::size_t i = 0;
  for (auto& [station, color] : colors) color = kPalette[i++ % kPalette.size()];
  return colors;
}

// (run index in time order, station, value) of a measurement.
struct Point {
  std::size_t index;
  const std::string* station;
  double value;
};
std::vector<Point> points_of(const std::vector<FleetRun>& runs, const std::string& name) {
  std::vector<Point> out;
  for (std::size_t i = 0; i < runs.size(); ++i)
    for (const Measurement& m : runs[i].measurements)
      if (m.name == name && m.value && m.outcome != MeasurementOutcome::kSkipped) out.push_back({i, &runs[i].run.info.station_id, *m.value});
  return out;
}

ChartSeries level(const std::string& name, const std::string& color, double x0, double x1, double y) {
  return {name, color, {{x0, y}, {x1, y}}, true};
}

std::string control_chart(const std::vector<FleetRun>& runs, const MeasurementStats& s, const std::map<std::string, std::string>& colors,
                          std::size_t& beyond) {
  const std::vector<Point> pts = points_of(runs, s.name);
  std::map<std::string, ChartSeries> by_station;
  double mr = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    auto [it, fresh] = by_station.try_emplace(*pts[i].station, ChartSeries{*pts[i].station, colors.at(*pts[i].station), {}, false});
    it->second.points.emplace_back(static_cast<double>(pts[i].index), pts[i].value);
    if (i > 0) mr += std::abs(pts[i].value - pts[i - 1].value);
  }
  mr = pts.size() > 1 ? mr / static_cast<double>(pts.size() - 1) : 0.0;
  const double ucl = s.mean + kMovingRangeToSigma * mr, lcl = s.mean - kMovingRangeToSigma * mr;
  ChartSeries out_of_control{"beyond the control limits", "#d62728", {}, false};
  for (const Point& p : pts)
    if (p.value > ucl || p.value < lcl) out_of_control.points.emplace_back(static_cast<double>(p.index), p.value);
  beyond = out_of_control.points.size();
  const double x0 = 0, x1 = static_cast<double>(std::max<std::size_t>(runs.size(), 2) - 1);
  std::vector<ChartSeries> series;
  for (auto& [station, ser] : by_station) series.push_back(std::move(ser));
  series.push_back(level("centre", "#444444", x0, x1, s.mean));
  series.push_back(level("control limits", "#ff7f0e", x0, x1, ucl));
  series.push_back(level("", "#ff7f0e", x0, x1, lcl));
  if (s.high) series.push_back(level("limits", "#d62728", x0, x1, *s.high));
  if (s.low) series.push_back(level(s.high ? "" : "limits", "#d62728", x0, x1, *s.low));
  if (!out_of_control.points.empty()) series.push_back(std::move(out_of_control));
  return svg_chart(fmt::format("{}: individuals chart (UCL {}, LCL {})", s.name, num(ucl), num(lcl)), "run (in time order)",
                   s.name + " (" + s.unit + ")", series);
}

std::string histogram(const std::vector<FleetRun>& runs, const MeasurementStats& s) {
  const std::vector<Point> pts = points_of(runs, s.name);
  double lo = s.min, hi = s.max;
  if (s.low) lo = std::min(lo, *s.low);
  if (s.high) hi = std::max(hi, *s.high);
  if (pts.empty() || !(hi > lo)) return "";
  const double width = (hi - lo) / kHistogramBins;
  std::vector<double> counts(kHistogramBins, 0.0);
  for (const Point& p : pts) counts[std::min(kHistogramBins - 1, static_cast<std::size_t>((p.value - lo) / width))] += 1;
  ChartSeries bars{"runs", "#1f77b4", {{lo, 0.0}}, true};
  for (std::size_t b = 0; b < kHistogramBins; ++b) {
    bars.points.emplace_back(lo + width * static_cast<double>(b), counts[b]);
    bars.points.emplace_back(lo + width * static_cast<double>(b + 1), counts[b]);
  }
  bars.points.emplace_back(hi, 0.0);
  const double top = *std::max_element(counts.begin(), counts.end());
  std::vector<ChartSeries> series{bars};
  if (s.low) series.push_back({"limits", "#d62728", {{*s.low, 0.0}, {*s.low, top}}, true});
  if (s.high) series.push_back({s.low ? "" : "limits", "#d62728", {{*s.high, 0.0}, {*s.high, top}}, true});
  return svg_chart(s.name + ": histogram against the limits", s.name + " (" + s.unit + ")", "runs", series);
}

// The pass rate of the runs of each day, over all stations and per station.
std::string yield_over_time(const std::vector<FleetRun>& runs, const std::map<std::string, std::string>& colors) {
  std::map<std::string, std::map<std::string, std::pair<int, int>>> days;  // series: day: (passed, runs)
  std::vector<std::string> all_days;
  for (const FleetRun& r : runs) {
    const std::string day = r.run.info.started.substr(0, 10);
    for (const std::string& series : {std::string("all stations"), r.run.info.station_id}) {
      auto& [passed, count] = days[series][day];
      passed += r.run.outcome == "PASS" ? 1 : 0;
      ++count;
    }
    if (all_days.empty() || all_days.back() != day) all_days.push_back(day);
  }
  std::vector<ChartSeries> series;
  for (const auto& [name, by_day] : days) {
    ChartSeries s{name, name == "all stations" ? "#222222" : colors.at(name), {}, true};
    for (std::size_t d = 0; d < all_days.size(); ++d)
      if (const auto it = by_day.find(all_days[d]); it != by_day.end())
        s.points.emplace_back(static_cast<double>(d), 100.0 * it->second.first / it->second.second);
    ChartSeries dots{"", s.color, s.points, false};  // a day alone shows too
    series.push_back(std::move(s));
    series.push_back(std::move(dots));
  }
  const std::string span = all_days.empty() ? "" : all_days.front() + " (day 0) to " + all_days.back();
  return svg_chart("Pass rate of the runs per day", "day, " + span, "runs passed (%)", series);
}

std::string yield_table(const FleetStats& stats) {
  std::string rows;
  for (const YieldRow& y : stats.yields)
    rows += fmt::format("<tr class=\"yield {}\"><td>{}</td><td>{}</td><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>"
                        "<td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td></tr>",
                        y.first_pass < y.first_attempts ? "below" : "", markup_escape(y.by), markup_escape(y.key), markup_escape(y.kind),
                        y.runs, y.aborted, y.duts, y.first_attempts ? pct(y.first_pass_yield()) : "-", pct(y.final_yield()),
                        pct(y.retest_rate()));
  return "<table id=\"yields\"><tr><th>by</th><th></th><th>procedure</th><th>runs</th><th>aborted</th><th>DUTs</th><th>first-pass yield</th>"
         "<th>final yield</th><th>retest rate</th></tr>" + rows + "</table>"
         "<p class=\"note\">ABORTED runs are left out of the yields; ERROR and TIMEOUT count as not passed. First-pass yield: of the DUTs "
         "whose first attempt is in the group, those it passed; final yield: of the DUTs tested in the group, those whose last run in it "
         "passed; retest rate: of the group's runs, those that were a later attempt.</p>";
}

std::string comparison_table(const std::vector<StationComparison>& stations, const std::string& measurement, const std::string& unit,
                             std::string& apart) {
  std::string rows;
  for (const StationComparison& c : stations) {
    rows += fmt::format("<tr class=\"{}\"><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>"
                        "<td class=\"n\">{:+.1f}</td><td class=\"n\">{}</td><td class=\"n\">{:+.1f}</td></tr>",
                        c.stands_apart() ? "apart" : "", markup_escape(c.station), c.count, num(c.mean), num(c.sd), c.offset_z,
                        num(c.trend_per_run), c.trend_z);
    if (c.drifts())
      apart += fmt::format("<li class=\"apart\">Station <b>{}</b> drifts in {}: {} {} per run over its {} runs ({:.1f} standard errors).</li>",
                           markup_escape(c.station), markup_escape(measurement), num(c.trend_per_run), markup_escape(unit), c.count, c.trend_z);
    if (c.offset())
      apart += fmt::format("<li class=\"apart\">Station <b>{}</b> is offset in {}: its mean {} {} is {:.1f} standard errors from the other "
                           "stations'.</li>", markup_escape(c.station), markup_escape(measurement), num(c.mean), markup_escape(unit), c.offset_z);
  }
  return "<table class=\"stations\"><tr><th>station</th><th>n</th><th>mean</th><th>sd</th><th>offset (z)</th><th>trend per run</th>"
         "<th>trend (z)</th></tr>" + rows + "</table>";
}

std::string failures_table(const FleetStats& stats) {
  if (stats.failures.empty()) return "<p>No run failed.</p>";
  std::string rows;
  for (const FailedRun& f : stats.failures) {
    std::string what;
    for (const Measurement& m : f.failed)
      what += fmt::format("{}{} = {} {} ({} .. {})", what.empty() ? "" : "; ", markup_escape(m.name), opt(m.value), markup_escape(m.unit),
                          opt(m.low), opt(m.high));
    if (what.empty()) what = markup_escape(f.why);
    rows += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>", markup_escape(f.run.info.started),
                        markup_escape(f.run.info.station_id), markup_escape(f.run.info.dut_serial), markup_escape(f.run.outcome), what,
                        markup_escape(f.run.info.id));
  }
  return "<table id=\"failures\"><tr><th>started</th><th>station</th><th>DUT</th><th>outcome</th><th>what failed</th><th>run</th></tr>" +
         rows + "</table>";
}

// A trend over values in time order that outliers (a failed DUT's value) cannot make: the slope is
// Theil and Sen's (the median of the slopes between every two values), its z Spearman's rank
// correlation with the order times sqrt(n - 1) (about standard normal without a trend).
std::pair<double, double> trend(const std::vector<double>& values) {
  const std::size_t n = values.size();
  if (n < 3) return {0.0, 0.0};
  std::vector<double> slopes;
  slopes.reserve(n * (n - 1) / 2);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) slopes.push_back((values[j] - values[i]) / static_cast<double>(j - i));
  std::nth_element(slopes.begin(), slopes.begin() + static_cast<std::ptrdiff_t>(slopes.size() / 2), slopes.end());
  const double slope = slopes[slopes.size() / 2];
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> rank(n);
  for (std::size_t r = 0; r < n;) {  // ties share their mean rank
    std::size_t end = r;
    while (end + 1 < n && values[order[end + 1]] == values[order[r]]) ++end;
    for (std::size_t k = r; k <= end; ++k) rank[order[k]] = 0.5 * static_cast<double>(r + end);
    r = end + 1;
  }
  const double mean = 0.5 * static_cast<double>(n - 1);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = static_cast<double>(i) - mean, dy = rank[i] - mean;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  const double rho = syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
  return {slope, rho * std::sqrt(static_cast<double>(n - 1))};
}

}  // namespace

const std::vector<std::string>& fleet_key_measurements() {
  static const std::vector<std::string> keys{"dtheta1_deg", "dtheta2_deg", "scale", "ldv_latency_ms", "dtheta1_sigma_deg",
                                             "dtheta2_sigma_deg", "fit_residual_rms_mps"};
  return keys;
}

std::vector<StationComparison> compare_stations(const std::vector<FleetRun>& runs, const std::string& measurement) {
  std::map<std::string, std::vector<double>> by_station;
  for (const Point& p : points_of(runs, measurement)) by_station[*p.station].push_back(p.value);
  const auto mean_sd = [](const std::vector<double>& v) {
    double m = 0, ss = 0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    for (double x : v) ss += (x - m) * (x - m);
    return std::pair{m, v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0};
  };
  std::vector<StationComparison> out;
  for (const auto& [station, values] : by_station) {
    StationComparison c{station, values.size()};
    std::tie(c.mean, c.sd) = mean_sd(values);
    // Against the median of the other stations' means, so that one drifting station does not make
    // the others look apart. The median of k means of variance s2 has a variance of about
    // (pi / 2) s2 / k (a normal sample's median).
    std::vector<double> other_means;
    double other_variance = 0;  // the mean of the other stations' squared standard errors
    for (const auto& [other, v] : by_station)
      if (other != station && v.size() > 1) {
        const auto [m, sd] = mean_sd(v);
        other_means.push_back(m);
        other_variance += sd * sd / static_cast<double>(v.size());
      }
    if (!other_means.empty() && values.size() > 1) {
      std::sort(other_means.begin(), other_means.end());
      const std::size_t half = other_means.size() / 2, k = other_means.size();
      const double reference = k % 2 ? other_means[half] : 0.5 * (other_means[half - 1] + other_means[half]);
      const double reference_variance = (k > 2 ? std::acos(0.0) : 1.0) * other_variance / static_cast<double>(k * k);
      const double se = std::sqrt(c.sd * c.sd / static_cast<double>(values.size()) + reference_variance);
      c.offset_z = se > 0 ? (c.mean - reference) / se : 0.0;
    }
    std::tie(c.trend_per_run, c.trend_z) = trend(values);
    out.push_back(c);
  }
  return out;
}

void write_fleet_report(const std::vector<FleetRun>& runs, const FleetStats& stats, const std::string& source, const std::string& filter,
                        const std::filesystem::path& file) {
  const auto colors = station_colors(runs);
  std::string sections, apart_all;
  for (const std::string& key : fleet_key_measurements()) {
    const auto it = std::find_if(stats.measurements.begin(), stats.measurements.end(), [&](const MeasurementStats& m) { return m.name == key; });
    if (it == stats.measurements.end() || it->count == 0) continue;
    const MeasurementStats& s = *it;
    std::size_t beyond = 0;
    const std::string chart = control_chart(runs, s, colors, beyond);
    std::string apart;
    const std::string stations = comparison_table(compare_stations(runs, key), key, s.unit, apart);
    apart_all += apart;
    sections += fmt::format(
        "<section class=\"measurement\" id=\"m-{0}\"><h3>{0} ({1})</h3><p>n {2}, mean {3}, sd {4}, min {5}, max {6}; limits {7} .. {8}; "
        "Cpk <b>{9}</b>; {10} run{11} beyond the control limits{12}.</p>{13}{14}{15}<ul class=\"apart\">{16}</ul></section>",
        markup_escape(s.name), markup_escape(s.unit), s.count, num(s.mean), num(s.sd), num(s.min), num(s.max), opt(s.low), opt(s.high),
        capability_text(s), beyond, beyond == 1 ? "" : "s",
        s.limits_differ ? "; some runs were judged against other limits than those in force" : "", chart, histogram(runs, s), stations,
        apart);
  }
  std::string measurement_rows;
  for (const MeasurementStats& s : stats.measurements) {
    std::string versions;
    for (const auto& [v, n] : s.limits_versions) versions += fmt::format("{}{} ({})", versions.empty() ? "" : ", ", markup_escape(v), n);
    measurement_rows += fmt::format(
        "<tr class=\"{}\"><td>{}</td><td>{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td>"
        "<td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td class=\"n\">{}</td><td>{}</td></tr>",
        s.cpk && *s.cpk < 1.33 ? "low-cpk" : "", markup_escape(s.name), markup_escape(s.unit), s.count, num(s.mean), num(s.sd), num(s.min),
        num(s.max), opt(s.low), opt(s.high), capability_text(s), versions);
  }
  const std::string first = runs.empty() ? "-" : runs.front().run.info.started, last = runs.empty() ? "-" : runs.back().run.info.started;
  const std::string html = fmt::format(R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>Fleet report: {runs} runs</title>
<style>
body {{ font-family: sans-serif; margin: 2em; color: #222; max-width: 1100px; }}
table {{ border-collapse: collapse; margin: 1em 0; }} td, th {{ border: 1px solid #ccc; padding: 3px 8px; }} td.n {{ text-align: right; }}
tr.below td:nth-child(6), tr.low-cpk td:nth-child(10) {{ background: #fff3e0; }} tr.apart, li.apart {{ background: #ffebee; }}
svg.chart {{ width: 100%; max-width: 640px; display: block; margin: 1em 0; }}
section.measurement {{ border-top: 1px solid #ddd; margin-top: 2em; }}
.grid {{ stroke: #eee; }} .tick {{ font-size: 10px; fill: #555; }} .label {{ font-size: 11px; }} .title {{ font-size: 13px; font-weight: bold; }}
</style></head><body>
<h1>Fleet report</h1>
<p id="scope">{runs} finished runs from {source}{filter}, {first} to {last}.</p>
<ul id="stands-apart">{apart}</ul>
<h2>Yield</h2>
{yield_chart}
{yields}
<h2>Measurements</h2>
<table id="measurements"><tr><th>measurement</th><th>unit</th><th>n</th><th>mean</th><th>sd</th><th>min</th><th>max</th><th>low</th><th>high</th><th>Cpk</th><th>limits versions (runs)</th></tr>
{measurement_rows}</table>
<p>Cpk against the limits in force (those of the latest run), from each DUT's first finished run only, with its 95 % interval, and only from 30 values up; below 1.33 shaded. Control limits: the mean plus and minus 2.66 average moving ranges.</p>
{sections}
<h2>Runs that did not pass</h2>
{failures}
</body></html>
)",
                                       fmt::arg("runs", stats.runs), fmt::arg("source", markup_escape(source)),
                                       fmt::arg("filter", filter.empty() ? "" : " (" + markup_escape(filter) + ")"), fmt::arg("first", first),
                                       fmt::arg("last", last), fmt::arg("apart", apart_all),
                                       fmt::arg("yield_chart", yield_over_time(runs, colors)), fmt::arg("yields", yield_table(stats)),
                                       fmt::arg("measurement_rows", measurement_rows), fmt::arg("sections", sections),
                                       fmt::arg("failures", failures_table(stats)));
  write_file_whole(file, [&](std::FILE* f) { std::fwrite(html.data(), 1, html.size(), f); });
}

}  // namespace ldvrig::rig
