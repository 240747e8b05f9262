// `ocelot plot DIR`: the paper's figures of a run (docs/plots.md), as PNG and SVG in DIR/plots/.
//
// The figures are drawn by gnuplot, not here: this file reads DIR/trajectory.csv and
// DIR/summary.json, writes the plotted data to DIR/plots/<figure>.dat and a gnuplot script per
// figure to DIR/plots/<figure>.gp, and runs gnuplot on each script inside DIR/plots (so that a
// script can be rerun, or edited and rerun, there by hand).
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "ocelot/csv_fields.hpp"
#include "ocelot/error.hpp"
#include "ocelot/output.hpp"
#include "ocelot/params.hpp"
#include "ocelot/run_files.hpp"
#include "ocelot/solver.hpp"

namespace fs = std::filesystem;

namespace ocelot::cli {

using csv::trim;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string num(double v) {
  if (std::isnan(v)) return "NaN";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string plural(size_t n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// ---------------------------------------------------------------------------------------------
// trajectory.csv and summary.json, through the core's readers (ocelot/run_files.hpp).

using Table = TrajectoryTable;

// The table; a last line cut while written is left out with a warning. Throws when the file
// cannot be read, has a bad row, or has no complete row.
Table readTrajectory(const std::string& shown, std::vector<std::string>& warnings) {
  Table t;
  try {
    t = readTrajectoryFile(shown);
  } catch (const Error& e) {
    throw Error(std::string("plot: ") + e.what());
  }
  const std::string cut = t.partial_last_line.empty()
                              ? std::string()
                              : "its last line is incomplete (" + t.partial_last_line + ")";
  if (t.numRows() == 0)
    throw Error("plot: " + shown + " has no complete data row" +
                (cut.empty() ? std::string(" (only the header: has the run written a knot yet?)")
                             : ": " + cut));
  if (!cut.empty())
    warnings.push_back(shown + " is truncated: " + cut + "; plotting what is there, the " +
                       plural(t.numRows(), "complete row", "complete rows") +
                       " (t = " + num(t.at(0, 0)) + " .. " + num(t.at(t.numRows() - 1, 0)) + " s)");
  return t;
}

struct MpcIteration {
  double t, solve_time_s, solver_iterations;
  bool ok;  // status success or acceptable
};

struct Step {
  std::string foot;
  double liftoff, touchdown;  // NaN when not (yet) known
};

struct Summary {
  std::string missing_mpc;  // why there is no MPC figure; empty when there is one
  std::vector<MpcIteration> mpc;
  std::vector<Step> steps;
};

Summary readSummary(const fs::path& path, std::vector<std::string>& warnings) {
  Summary s;
  const std::string shown = path.string();
  if (!fs::exists(path)) {
    s.missing_mpc = "there is no " + shown;
    return s;
  }
  RunSummary file;
  try {
    file = readSummaryFile(shown);
  } catch (const Error& e) {
    warnings.push_back(std::string(e.what()) + "; it is not used");
    s.missing_mpc = shown + " could not be read";
    return s;
  }
  if (!file.has_mpc_iterations) {
    s.missing_mpc = shown + " has no mpc_iterations (not a receding-horizon run)";
  } else if (file.mpc_iterations.empty()) {
    s.missing_mpc = shown + " has an empty mpc_iterations list (no iteration finished yet)";
  } else {
    for (const SummaryIteration& it : file.mpc_iterations)
      s.mpc.push_back({it.t, it.solve_time_s, static_cast<double>(it.solver_iterations),
                       solveStatusNameSucceeded(it.status)});
  }
  // The walking_steps hook's key (docs/output-formats.md), when a hook wrote it.
  if (const JsonValue* steps = file.document.find("steps");
      steps && steps->kind == JsonValue::Kind::Array) {
    for (const JsonValue& st : steps->items) {
      const std::string foot = st.stringOr("foot");
      if (foot == "left" || foot == "right")
        s.steps.push_back({foot, st.numberOr("liftoff_time"), st.numberOr("touchdown_time")});
    }
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Figures and their gnuplot scripts.

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();

  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void add(const std::vector<double>& v) {
    for (double x : v) add(x);
  }
  bool empty() const { return lo > hi; }
  // The range widened by frac of its span on either side; a range of one value (or none) is
  // widened around it, so that gnuplot never sees an empty range.
  std::pair<double, double> padded(double frac) const {
    if (empty()) return {0, 1};
    const double span = hi - lo;
    const double scale = std::max(std::abs(lo), std::abs(hi));
    if (span <= 1e-9 * std::max(1.0, scale)) {
      const double pad = std::max(0.05 * scale, 1e-3);
      return {lo - pad, hi + pad};
    }
    return {lo - frac * span, hi + frac * span};
  }
};

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

const char* kBlue = "#1f77b4";
const char* kOrange = "#ff7f0e";
const char* kGreen = "#2ca02c";
const char* kRed = "#d62728";

std::string lineStyle(const char* color) {
  return std::string("with lines lw 2 lc rgb ") + quote(color);
}

struct Panel {
  std::string ylabel;
  std::pair<double, double> yrange{0, 1};
  std::vector<std::string> settings;  // extra gnuplot commands before the plot
  std::vector<std::string> plots;     // the plot elements
};

// A data file: a header comment and columns of equal length, or free text.
struct DataFile {
  std::string name;
  std::string text;
};

std::string columnsText(const std::string& comment, const std::vector<std::vector<double>>& cols) {
  std::ostringstream os;
  os << "# " << comment << "\n";
  const size_t n = cols.empty() ? 0 : cols[0].size();
  for (size_t r = 0; r < n; ++r) {
    for (size_t c = 0; c < cols.size(); ++c) os << (c ? " " : "") << num(cols[c][r]);
    os << "\n";
  }
  return os.str();
}

struct Figure {
  std::string name;         // file stem in DIR/plots
  std::string title;        // on the figure
  std::string description;  // for the report on stdout
  std::string xlabel = "time [s]";
  std::pair<double, double> xrange{0, 1};
  std::vector<Panel> panels;
  std::vector<DataFile> data;
};

std::string gnuplotScript(const Figure& f) {
  const int height = f.panels.size() >= 3 ? 900 : 750;
  std::ostringstream os;
  os << "# " << f.name << ".gp, written by `ocelot plot` (docs/plots.md). Run `gnuplot " << f.name
     << ".gp`\n# in this folder to redraw " << f.name << ".png and " << f.name << ".svg.\n";
  os << "set datafile missing \"NaN\"\n";
  os << "do for [fmt in \"png svg\"] {\n"
     << "  if (fmt eq \"png\") {\n"
     << "    set terminal pngcairo size 1200," << height << " enhanced font \"Sans,11\"\n"
     << "  } else {\n"
     << "    set terminal svg size 1200," << height
     << " dynamic enhanced font \"Sans,11\" background \"white\"\n"
     << "  }\n"
     << "  set output \"" << f.name << ".\".fmt\n"
     << "  set multiplot layout " << f.panels.size() << ",1 title " << quote(f.title)
     << " font \"Sans,14\" margins 0.09,0.97," << (height >= 900 ? "0.07" : "0.08")
     << ",0.91 spacing 0,0.035\n"
     << "  set xrange [" << num(f.xrange.first) << ":" << num(f.xrange.second) << "]\n";
  for (size_t p = 0; p < f.panels.size(); ++p) {
    const Panel& pan = f.panels[p];
    const bool last = p + 1 == f.panels.size();
    os << "  # panel " << p + 1 << "\n"
       << "  set ylabel " << quote(pan.ylabel) << "\n"
       << "  set yrange [" << num(pan.yrange.first) << ":" << num(pan.yrange.second) << "]\n"
       << "  set ytics autofreq\n  set grid xtics ytics\n  unset key\n";
    if (last)
      os << "  set format x \"%g\"\n  set xlabel " << quote(f.xlabel) << "\n";
    else
      os << "  set format x \"\"\n  unset xlabel\n";
    for (const auto& s : pan.settings) os << "  " << s << "\n";
    os << "  plot ";
    for (size_t i = 0; i < pan.plots.size(); ++i) os << (i ? ", \\\n       " : "") << pan.plots[i];
    os << "\n";
  }
  os << "  unset multiplot\n  set output\n}\n";
  return os.str();
}

struct Foot {
  std::string name;
  std::vector<std::pair<int, int>> fz;  // (point index, column)
  std::vector<std::pair<int, int>> pz;
};

std::optional<int> pointColumn(const std::vector<std::pair<int, int>>& cols, int point) {
  for (const auto& [i, c] : cols)
    if (i == point) return c;
  return std::nullopt;
}

std::vector<Foot> findFeet(const Table& t) {
  std::vector<Foot> feet{{"left", {}, {}}, {"right", {}, {}}};
  static const std::regex re("(left|right)_([0-9]+)_(fz|pz)");
  for (size_t c = 0; c < t.header.size(); ++c) {
    std::smatch m;
    if (!std::regex_match(t.header[c], m, re)) continue;
    Foot& f = feet[m[1] == "left" ? 0 : 1];
    (m[3] == "fz" ? f.fz : f.pz).emplace_back(std::stoi(m[2]), static_cast<int>(c));
  }
  for (auto& f : feet) {
    std::sort(f.fz.begin(), f.fz.end());
    std::sort(f.pz.begin(), f.pz.end());
  }
  return feet;
}

Panel linePanel(const std::string& ylabel, const std::string& file, int col,
                const std::vector<double>& v, const char* color) {
  Panel p;
  p.ylabel = ylabel;
  Range r;
  r.add(v);
  p.yrange = r.padded(0.05);
  p.plots.push_back(quote(file) + " using 1:" + std::to_string(col) + " " + lineStyle(color));
  return p;
}

// Figure 1 (the paper's Fig. 2): normal force and height of one right-foot contact point.
Figure contactPointFigure(const Table& t, const std::vector<double>& time, int point, int fz_col,
                          int pz_col) {
  Figure f;
  f.name = "contact_point";
  f.title = "Normal force and height of right-foot contact point " + std::to_string(point);
  f.description = "normal force and height of right-foot contact point " + std::to_string(point);
  const auto fz = t.columnValues(fz_col), pz = t.columnValues(pz_col);
  f.data.push_back(
      {"contact_point.dat", columnsText("time [s], right_" + std::to_string(point) +
                                            "_fz [N], right_" + std::to_string(point) + "_pz [m]",
                                        {time, fz, pz})});
  f.panels.push_back(linePanel("normal force f_z [N]", "contact_point.dat", 2, fz, kRed));
  f.panels.push_back(linePanel("height p_z [m]", "contact_point.dat", 3, pz, kBlue));
  return f;
}

// Figures 2 and 3 (the paper's Figs. 3 and 4): the x, y, z columns PREFIX_x.. in stacked panels.
std::optional<Figure> xyzFigure(const Table& t, const std::vector<double>& time,
                                const std::string& name, const std::string& prefix,
                                const std::string& title, const std::string& ylabel,
                                const std::string& unit, std::string& missing) {
  Figure f;
  f.name = name;
  f.title = title;
  std::vector<std::vector<double>> cols{time};
  std::string header = "time [s]";
  const char* colors[] = {kBlue, kOrange, kGreen};
  std::vector<std::string> absent;
  for (int k = 0; k < 3; ++k) {
    const std::string axis(1, "xyz"[k]);
    const int c = t.column(prefix + axis);
    if (c < 0) {
      absent.push_back(prefix + axis);
      continue;
    }
    cols.push_back(t.columnValues(c));
    header += ", " + prefix + axis + " [" + unit + "]";
    f.panels.push_back(linePanel(ylabel + " " + axis + " [" + unit + "]", name + ".dat",
                                 static_cast<int>(cols.size()), cols.back(), colors[k]));
  }
  missing.clear();
  for (size_t i = 0; i < absent.size(); ++i) missing += (i ? ", " : "") + absent[i];
  if (f.panels.empty()) return std::nullopt;
  f.data.push_back({name + ".dat", columnsText(header, cols)});
  return f;
}

struct Interval {
  double start, end;
};

// The runs of in-contact samples as time intervals, each reaching half way to the neighbouring
// samples (and to the ends of the trajectory).
std::vector<Interval> contactIntervals(const std::vector<double>& time,
                                       const std::vector<bool>& on) {
  std::vector<Interval> out;
  const size_t n = time.size();
  for (size_t a = 0; a < n; ++a) {
    if (!on[a]) continue;
    size_t b = a;
    while (b + 1 < n && on[b + 1]) ++b;
    out.push_back({a == 0 ? time[0] : 0.5 * (time[a - 1] + time[a]),
                   b + 1 == n ? time[n - 1] : 0.5 * (time[b] + time[b + 1])});
    a = b;
  }
  return out;
}

// Figure 4: the contact phases per foot, from the feet's total normal forces.
std::optional<Figure> contactPhasesFigure(const Table& t, const std::vector<double>& time,
                                          const std::vector<Foot>& feet,
                                          const std::vector<Step>& steps, std::string& why_not) {
  const size_t n = time.size();
  std::vector<const Foot*> present;
  std::vector<std::vector<double>> totals;
  std::vector<double> all(n, 0.0);
  for (const Foot& foot : feet) {
    if (foot.fz.empty()) continue;
    present.push_back(&foot);
    std::vector<double> total(n, 0.0);
    for (size_t r = 0; r < n; ++r) {
      for (const auto& pc : foot.fz) {
        const double v = t.at(r, pc.second);
        if (std::isfinite(v)) total[r] += v;
      }
      all[r] += total[r];
    }
    totals.push_back(std::move(total));
  }
  // m g: the mean over time of the sum of all normal forces (trapezoidal, so that unevenly
  // spaced knots are weighted by the time they cover).
  double weight = 0;
  const double span = time.back() - time.front();
  if (n > 1 && span > 0) {
    for (size_t r = 0; r + 1 < n; ++r)
      weight += 0.5 * (all[r] + all[r + 1]) * (time[r + 1] - time[r]);
    weight /= span;
  } else {
    for (double v : all) weight += v / static_cast<double>(n);
  }
  if (!(weight > 0)) {
    why_not = "the mean total normal force is " + num(weight) +
              " N, so the robot's weight (m g) cannot be estimated from it";
    return std::nullopt;
  }
  const double threshold = 0.01 * weight;

  Figure f;
  f.name = "contact_phases";
  f.title = "Contact phases (in contact: foot normal force > 1% of m g = " + num(threshold) + " N)";
  Panel bars;
  bars.ylabel = "";  // the ytics name the rows
  bars.settings.push_back("set style fill solid 0.8 border");
  bars.settings.push_back("set grid xtics noytics");
  std::ostringstream intervals;
  intervals << "# contact phases: start [s], end [s], row; one block per row (gnuplot index)\n";
  std::ostringstream forces_header;
  forces_header << "time [s]";
  std::string ytics, desc;
  int block = 0, row = 0;
  const int rows_total =
      static_cast<int>(present.size()) +
      static_cast<int>(std::count_if(present.begin(), present.end(), [&](const Foot* ft) {
        return std::any_of(steps.begin(), steps.end(),
                           [&](const Step& s) { return s.foot == ft->name; });
      }));
  auto addBlock = [&](const std::vector<Interval>& iv, int y, const std::string& style) {
    if (iv.empty()) return;
    intervals << (block ? "\n\n" : "") << "# row " << y << "\n";
    for (const auto& i : iv) intervals << num(i.start) << " " << num(i.end) << " " << y << "\n";
    bars.plots.push_back("\"contact_phases.dat\" index " + std::to_string(block) +
                         " using (($1+$2)/2):3:(($2-$1)/2):(0.3) with boxxyerror " + style);
    ++block;
  };
  Panel force;
  force.ylabel = "foot normal force [N]";
  force.settings.push_back("set key top right opaque box");
  Range frange;
  frange.add(0.0);
  std::vector<std::vector<double>> force_cols{time};
  for (size_t k = 0; k < present.size(); ++k) {
    const Foot& foot = *present[k];
    const char* color = foot.name == "left" ? kBlue : kRed;
    std::vector<bool> on(n);
    for (size_t r = 0; r < n; ++r) on[r] = totals[k][r] > threshold;
    const auto iv = contactIntervals(time, on);
    double covered = 0;
    for (const auto& i : iv) covered += i.end - i.start;
    desc += std::string(desc.empty() ? "" : ", ") + foot.name + ": " +
            plural(iv.size(), "contact phase", "contact phases");
    if (span > 0) desc += ", " + num(std::round(100 * covered / span)) + "% of the time";
    const int y = rows_total - row++;
    ytics += std::string(ytics.empty() ? "" : ", ") + quote(foot.name + " contact") + " " +
             std::to_string(y);
    addBlock(iv, y, "lc rgb " + quote(color) + " notitle");
    std::vector<Interval> swings;
    for (const Step& s : steps) {
      if (s.foot != foot.name || std::isnan(s.liftoff)) continue;
      swings.push_back({s.liftoff, std::isnan(s.touchdown) ? time.back() : s.touchdown});
    }
    if (std::any_of(steps.begin(), steps.end(),
                    [&](const Step& s) { return s.foot == foot.name; })) {
      const int ys = rows_total - row++;
      ytics += ", " + quote(foot.name + " step") + " " + std::to_string(ys);
      addBlock(swings, ys, "lc rgb " + quote(color) + " fs pattern 4 border notitle");
    }
    force_cols.push_back(totals[k]);
    forces_header << ", " << foot.name << " total normal force [N]";
    frange.add(totals[k]);
    force.plots.push_back("\"contact_forces.dat\" using 1:" + std::to_string(k + 2) + " " +
                          lineStyle(color) + " title " + quote(foot.name + " foot"));
  }
  if (bars.plots.empty())  // no foot is ever in contact: an empty timeline
    bars.plots.push_back("-10 notitle");
  bars.settings.push_back("set ytics (" + ytics + ")");
  bars.yrange = {0.4, rows_total + 0.6};
  if (!steps.empty())
    f.title += "\nhatched: the steps in summary.json, from liftoff to touchdown (or to the end)";
  force.plots.push_back(num(threshold) + " with lines dt 2 lw 1.5 lc rgb \"black\" title " +
                        quote("threshold: 1% of m g = " + num(threshold) + " N"));
  frange.add(threshold);
  force.yrange = frange.padded(0.05);
  f.panels.push_back(std::move(bars));
  f.panels.push_back(std::move(force));
  f.data.push_back({"contact_phases.dat", intervals.str()});
  f.data.push_back({"contact_forces.dat", columnsText(forces_header.str(), force_cols)});
  f.description = "contact phases per foot (m g ~ " + num(weight) + " N; " + desc + ")";
  return f;
}

// Figure 5: solve time and solver iterations per MPC iteration.
Figure mpcFigure(const std::vector<MpcIteration>& its) {
  const size_t n = its.size();
  // Over the simulated time t when every t is known and increasing; else over the index.
  bool by_time = true;
  for (size_t k = 0; k < n; ++k)
    if (!std::isfinite(its[k].t) || (k > 0 && !(its[k].t > its[k - 1].t))) by_time = false;
  std::vector<double> index(n), t(n), solve(n), iters(n), ok(n), budget(n, kNaN);
  Range xr, sr, ir;
  size_t failed = 0;
  for (size_t k = 0; k < n; ++k) {
    index[k] = static_cast<double>(k);
    t[k] = its[k].t;
    solve[k] = its[k].solve_time_s;
    iters[k] = its[k].solver_iterations;
    ok[k] = its[k].ok ? 1 : 0;
    failed += its[k].ok ? 0 : 1;
    xr.add(by_time ? t[k] : index[k]);
    sr.add(solve[k]);
    ir.add(iters[k]);
  }
  // The simulated time an iteration executes (the next one's t minus its own): the wall-time
  // budget of a real-time controller.
  for (size_t k = 0; by_time && n > 1 && k < n; ++k) {
    budget[k] = k + 1 < n ? t[k + 1] - t[k] : t[k] - t[k - 1];
    sr.add(budget[k]);
  }
  sr.add(0.0);
  ir.add(0.0);
  Figure f;
  f.name = "mpc_timing";
  f.title = "MPC iterations: solve time and solver iterations";
  f.description = "solve time and solver iterations of " +
                  plural(n, "MPC iteration", "MPC iterations") +
                  (failed ? " (" + std::to_string(failed) + " failed)" : "");
  f.xlabel = by_time ? "simulated time at the start of the iteration [s]" : "MPC iteration";
  auto xp = xr.padded(0.02);
  if (!xr.empty() && xr.hi > xr.lo) {  // room for the bars of the first and last iteration
    const double half = 0.5 * (xr.hi - xr.lo) / static_cast<double>(std::max<size_t>(n - 1, 1));
    xp = {xr.lo - half, xr.hi + half};
  }
  f.xrange = xp;
  const std::string x = by_time ? "2" : "1";
  f.data.push_back(
      {"mpc_timing.dat",
       columnsText("iteration, t [s], solve_time_s [s], solver_iterations, ok (status success or "
                   "acceptable), simulated time per iteration [s]",
                   {index, t, solve, iters, ok, budget})});
  Panel time;
  time.ylabel = "solve time [s]";
  time.yrange = {0, 1.35 * sr.padded(0.0).second};  // room for the key
  time.settings.push_back("set key top right opaque box");
  time.plots.push_back("\"mpc_timing.dat\" using " + x +
                       ":3 with linespoints lw 1.5 pt 7 ps 0.6 lc rgb " + quote(kBlue) +
                       " title \"solve time\"");
  if (by_time && n > 1)
    time.plots.push_back("\"mpc_timing.dat\" using " + x +
                         ":6 with steps dt 2 lw 1.5 lc rgb \"black\" title "
                         "\"simulated time per iteration (real-time budget)\"");
  if (failed)
    time.plots.push_back("\"mpc_timing.dat\" using " + x +
                         ":($5 == 0 ? $3 : 1/0) with points pt 2 ps 1.8 lw 2 lc rgb " +
                         quote(kRed) + " title \"failed solve (shifted plan applied)\"");
  Panel it;
  it.ylabel = "solver iterations";
  it.yrange = {0, ir.padded(0.08).second};
  it.settings.push_back("set style fill solid 0.6 border");
  it.settings.push_back("set boxwidth 0.8 relative");
  it.plots.push_back("\"mpc_timing.dat\" using " + x + ":4 with boxes lc rgb " + quote(kOrange) +
                     " notitle");
  f.panels.push_back(std::move(time));
  f.panels.push_back(std::move(it));
  return f;
}

// ---------------------------------------------------------------------------------------------
// Running gnuplot.

std::optional<std::string> findOnPath(const std::string& exe) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string d;
  while (std::getline(dirs, d, ':')) {
    const std::string candidate = (d.empty() ? std::string(".") : d) + "/" + exe;
    struct stat st;
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        ::access(candidate.c_str(), X_OK) == 0)
      return candidate;
  }
  return std::nullopt;
}

struct ProcessResult {
  int exit_code;  // -1: did not start or was killed
  std::string output;
};

// Runs EXE SCRIPT in DIR with stdin from /dev/null, collecting stdout and stderr.
ProcessResult runIn(const std::string& dir, const std::string& exe, const std::string& script) {
  int fds[2];
  if (::pipe(fds) != 0) throw Error("plot: cannot create a pipe to run gnuplot");
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error("plot: cannot start gnuplot (fork failed)");
  }
  if (pid == 0) {
    ::dup2(fds[1], 1);
    ::dup2(fds[1], 2);
    ::close(fds[0]);
    ::close(fds[1]);
    const int null = ::open("/dev/null", O_RDONLY);
    if (null >= 0) ::dup2(null, 0);
    if (::chdir(dir.c_str()) != 0) ::_exit(126);
    std::vector<char*> argv{const_cast<char*>(exe.c_str()), const_cast<char*>(script.c_str()),
                            nullptr};
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  ProcessResult r{-1, ""};
  char buf[4096];
  ssize_t got;
  while ((got = ::read(fds[0], buf, sizeof buf)) > 0 || (got < 0 && errno == EINTR))
    if (got > 0) r.output.append(buf, static_cast<size_t>(got));
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  return r;
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out) throw Error("plot: cannot write " + path.string());
}

struct PlotOptions {
  std::string dir;
  int point = 0;
  bool help = false;
};

PlotOptions parsePlotArgs(const std::vector<std::string>& args) {
  PlotOptions o;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a == "--point") {
      if (i + 1 >= args.size()) throw ConfigError("plot: --point needs a value");
      const std::string v = args[++i];
      char* end = nullptr;
      const long p = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || p < 0 || p > 1000000)
        throw ConfigError("plot: --point needs a contact point index (0, 1, ...), not '" + v + "'");
      o.point = static_cast<int>(p);
    } else if (a.rfind("--", 0) == 0) {
      const std::string near = closestMatch(a, {"--point", "--help"});
      throw ConfigError("plot: unknown option '" + a + "'" +
                        (near.empty() ? std::string() : " (did you mean '" + near + "'?)"));
    } else if (o.dir.empty()) {
      o.dir = a;
    } else {
      throw ConfigError("plot: unexpected argument '" + a + "'");
    }
  }
  if (!o.help && o.dir.empty()) throw ConfigError("plot: missing DIR argument (see --help)");
  return o;
}

std::string pointList(const std::vector<std::pair<int, int>>& cols) {
  std::string s;
  for (size_t i = 0; i < cols.size(); ++i) s += (i ? ", " : "") + std::to_string(cols[i].first);
  return s;
}

}  // namespace

int cmdPlot(const std::vector<std::string>& args) {
  try {
    const PlotOptions o = parsePlotArgs(args);
    if (o.help) {
      std::cout
          << "usage: ocelot plot DIR [--point N]\n\n"
             "Draws the figures of a run written by 'ocelot run CONFIG --output DIR' with\n"
             "gnuplot, as PNG and SVG files in DIR/plots/ (next to the gnuplot scripts *.gp\n"
             "and their data *.dat, to redraw by hand):\n"
             "  contact_point     normal force and height of right-foot contact point N\n"
             "  com_position      CoM position x, y, z\n"
             "  angular_momentum  centroidal angular momentum x, y, z\n"
             "  contact_phases    contact phases per foot: in contact while the foot's total\n"
             "                    normal force exceeds 1% of m g (the mean over time of the\n"
             "                    sum of all normal forces)\n"
             "  mpc_timing        solve time and solver iterations per MPC iteration\n"
             "                    (from summary.json)\n"
             "Figures whose columns are missing are skipped with a note; a truncated\n"
             "trajectory.csv is plotted up to its last complete row, with a warning.\n"
             "Needs gnuplot on PATH (Debian/Ubuntu: apt-get install gnuplot-nox). See\n"
             "docs/plots.md.\n\n"
             "options:\n"
             "  --point N   right-foot contact point of the contact_point figure (default 0)\n";
      return 0;
    }
    const fs::path dir(o.dir);
    if (!fs::is_directory(dir))
      throw Error("plot: '" + o.dir + "' is not a directory (expected the --output DIR of a run)");
    const fs::path traj_path = dir / "trajectory.csv";
    const std::string traj_shown = traj_path.string();
    if (!fs::exists(traj_path))
      throw Error("plot: " + traj_shown +
                  " not found: DIR must be the output folder of 'ocelot run CONFIG --output DIR'");

    std::vector<std::string> warnings;
    auto flushWarnings = [&] {
      for (const auto& w : warnings) std::cerr << "ocelot: warning: " << w << "\n";
      warnings.clear();
    };
    const Table t = readTrajectory(traj_shown, warnings);
    flushWarnings();
    const Summary summary = readSummary(dir / "summary.json", warnings);
    flushWarnings();

    const std::vector<double> time = t.columnValues(0);
    Range tr;
    tr.add(time);
    const auto xrange = tr.padded(0.0);
    std::vector<Figure> figures;
    std::vector<std::pair<std::string, std::string>> skipped;  // figure, reason

    const auto feet = findFeet(t);
    const Foot& right = feet[1];
    if (right.fz.empty()) {
      skipped.emplace_back("contact_point",
                           traj_shown + " has no right-foot normal force columns right_<i>_fz");
    } else {
      const auto fz = pointColumn(right.fz, o.point);
      const auto pz = pointColumn(right.pz, o.point);
      if (!fz)
        throw Error("plot: --point " + std::to_string(o.point) + ": " + traj_shown +
                    " has right-foot contact points " + pointList(right.fz) + " (right_<i>_fz)");
      if (!pz)
        skipped.emplace_back("contact_point", traj_shown + " has no column right_" +
                                                  std::to_string(o.point) + "_pz");
      else
        figures.push_back(contactPointFigure(t, time, o.point, *fz, *pz));
    }
    std::string missing;
    if (auto f = xyzFigure(t, time, "com_position", "com_", "Centre of mass position (world)",
                           "CoM", "m", missing)) {
      f->description = "CoM position" + (missing.empty() ? "" : " (no " + missing + ")");
      figures.push_back(std::move(*f));
    } else {
      skipped.emplace_back("com_position", traj_shown + " has no columns " + missing);
    }
    if (auto f = xyzFigure(t, time, "angular_momentum", "momentum_ang_",
                           "Centroidal angular momentum (about the CoM, world orientation)",
                           "angular momentum", "kg m^2/s", missing)) {
      f->description = "angular momentum" + (missing.empty() ? "" : " (no " + missing + ")");
      figures.push_back(std::move(*f));
    } else {
      skipped.emplace_back("angular_momentum", traj_shown + " has no columns " + missing);
    }
    if (feet[0].fz.empty() && right.fz.empty()) {
      skipped.emplace_back("contact_phases", traj_shown +
                                                 " has no normal force columns "
                                                 "left_<i>_fz or right_<i>_fz");
    } else {
      std::string why;
      if (auto f = contactPhasesFigure(t, time, feet, summary.steps, why))
        figures.push_back(std::move(*f));
      else
        skipped.emplace_back("contact_phases", why);
    }
    if (summary.mpc.empty())
      skipped.emplace_back("mpc_timing", summary.missing_mpc);
    else
      figures.push_back(mpcFigure(summary.mpc));
    for (auto& f : figures)
      if (f.name != "mpc_timing") f.xrange = xrange;

    for (const auto& [name, why] : skipped)
      std::cerr << "ocelot: note: skipped figure " << name << ": " << why << "\n";
    if (figures.empty())
      throw Error("plot: nothing to plot in " + o.dir + " (see the notes above)");

    const fs::path out_dir = dir / "plots";
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) throw Error("plot: cannot create " + out_dir.string() + ": " + ec.message());
    for (const auto& [name, files] : plotFigureFiles()) {  // stale files of skipped figures
      const std::string& figure = name;  // a lambda cannot capture a structured binding (clang)
      if (std::any_of(figures.begin(), figures.end(),
                      [&](const Figure& f) { return f.name == figure; }))
        continue;
      for (const char* ext : {".png", ".svg", ".gp"}) fs::remove(out_dir / (name + ext), ec);
      for (const auto& d : files) fs::remove(out_dir / d, ec);
    }
    for (const auto& f : figures) {
      for (const auto& d : f.data) writeText(out_dir / d.name, d.text);
      writeText(out_dir / (f.name + ".gp"), gnuplotScript(f));
    }

    const auto gnuplot = findOnPath("gnuplot");
    if (!gnuplot)
      throw Error(
          "plot: gnuplot not found on PATH; install it (Debian/Ubuntu: apt-get install "
          "gnuplot-nox) and run again (the scripts and data are already in " +
          out_dir.string() + ")");
    std::vector<std::string> failures;
    for (const auto& f : figures) {
      const ProcessResult r = runIn(out_dir.string(), *gnuplot, f.name + ".gp");
      const std::string output = trim(r.output);
      const bool drawn = r.exit_code == 0 && fs::exists(out_dir / (f.name + ".png")) &&
                         fs::exists(out_dir / (f.name + ".svg"));
      if (!drawn) {
        failures.push_back(f.name + ".gp (exit code " + std::to_string(r.exit_code) + ")" +
                           (output.empty() ? "" : ":\n" + output));
        continue;
      }
      if (!output.empty())
        std::cerr << "ocelot: warning: gnuplot on " << f.name << ".gp: " << output << "\n";
      std::cout << "wrote " << (out_dir / f.name).string() << ".png and .svg: " << f.description
                << "\n";
    }
    if (!failures.empty()) {
      std::string msg = "plot: gnuplot failed on ";
      for (size_t i = 0; i < failures.size(); ++i) msg += (i ? "\nand on " : "") + failures[i];
      throw Error(msg);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ocelot: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace ocelot::cli
