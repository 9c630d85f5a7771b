#include "facade/evaluation_report.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <tuple>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "facade/errors.h"
#include "facade/io.h"

namespace facade {

namespace {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

/// Segment sizes of Fig. 10, in % of the frame: [0, 1), [1, 2), [2, 5), [5, 10), [10, 20), [20, 100].
constexpr std::array<double, 6> kSizeBinsPercent{0.0, 1.0, 2.0, 5.0, 10.0, 20.0};

std::string fixed(double value, int decimals)
{
  if (!std::isfinite(value))
    return "–";
  std::ostringstream out;
  out << std::fixed << std::setprecision(decimals) << value;
  return out.str();
}

Json number(double value)
{
  return std::isfinite(value) ? Json(value) : Json(nullptr);
}

std::string percent(double fraction)
{
  return fixed(100.0 * fraction, 1);
}

/// The facade scores a report shows: against the fitted truth planes when there are any, else the exact ones.
const std::optional<FacadeEvaluation>& plotted(const MethodTotals& t)
{
  return t.fitted ? t.fitted : t.exact;
}

std::string angleFrame(const DatasetEvaluation& e)
{
  return e.metric ? "metric" : "(u, v, -" + fixed(e.options.facade.depth_scale, 2) + "·D)";
}

int sizeBin(double frame_share)
{
  int bin = 0;
  for (std::size_t b = 1; b < kSizeBinsPercent.size(); ++b)
    if (100.0 * frame_share >= kSizeBinsPercent[b])
      bin = static_cast<int>(b);
  return bin;
}

std::string sizeBinName(std::size_t b)
{
  std::ostringstream out;
  out << kSizeBinsPercent[b] << (b + 1 < kSizeBinsPercent.size() ? "-" + fixed(kSizeBinsPercent[b + 1], 0) : "+")
      << " %";
  return out.str();
}

/// Fig. 8's 10° bins, as FacadeEvaluation::angle_histogram holds them.
constexpr int kAngleBins = static_cast<int>(std::tuple_size<decltype(FacadeEvaluation::angle_histogram)>::value);

std::string angleBinName(int b)
{
  return std::to_string(10 * b) + "-" + std::to_string(10 * (b + 1));
}

/// The header cells of a markdown table whose columns after the first are the angle bins, and its rule.
void angleBinColumns(std::ostringstream& md)
{
  for (int b = 0; b < kAngleBins; ++b)
    md << " " << angleBinName(b) << "° |";
  md << "\n|---|";
  for (int b = 0; b < kAngleBins; ++b)
    md << "---:|";
  md << "\n";
}

/// The methods' names separated by spaces, for gnuplot's word().
std::string methodWords(const DatasetEvaluation& e)
{
  std::string words;
  for (const std::string& m : e.methods)
    words += (words.empty() ? "" : " ") + m;
  return words;
}

long long detectedFacades(const FacadeEvaluation& e)
{
  return std::count_if(e.facades.begin(), e.facades.end(), [](const FacadeComparison& f) { return f.detected; });
}

double chosenAngle(const FacadeComparison::Choice& c)
{
  return c.angle_metric_deg ? *c.angle_metric_deg : c.angle_uvd_deg;
}

Json confusionJson(const std::optional<ConfusionMatrix>& m)
{
  if (!m)
    return nullptr;
  return Json{{"tp", m->tp},
              {"fn", m->fn},
              {"fp", m->fp},
              {"tn", m->tn},
              {"building_recognised_percent", number(m->buildingRatePercent())},
              {"background_recognised_percent", number(m->backgroundRatePercent())},
              {"precision", number(m->precision())},
              {"recall", number(m->recall())},
              {"f_score", number(m->fScore())},
              {"accuracy", number(m->accuracy())}};
}

Json table4Json(const FacadeEvaluation& e, bool best)
{
  const FacadeEvaluation::Table4Row row = e.table4(best);
  const FacadeEvaluation::Table4Row uvd = e.table4(best, true);
  return Json{{"mean_angle_deg", number(row.mean_angle_deg)},
              {"mean_angle_uvd_deg", number(uvd.mean_angle_deg)},
              {"mean_share_percent", number(row.mean_share_percent)},
              {"facades", row.facades}};
}

Json facadesJson(const std::optional<FacadeEvaluation>& e)
{
  if (!e)
    return nullptr;
  const long long detected = detectedFacades(*e);
  return Json{{"facades", e->facades.size()},
              {"detected", detected},
              {"detection_rate", number(e->detectionRate())},
              {"angles", e->metric ? "metric" : "uvd"},
              {"mean_angle_deg", number(e->meanAngleDeg())},
              {"mean_angle_uvd_deg", number(e->meanAngleDeg(true))},
              {"angle_pixels", e->angle_pixels},
              {"angle_histogram", e->angle_histogram},
              {"uvd_angle_histogram", e->uvd_angle_histogram},
              {"largest", table4Json(*e, false)},
              {"best", table4Json(*e, true)}};
}

std::string csvField(const std::string& text)
{
  if (text.find_first_of(",\"\n") == std::string::npos)
    return text;
  std::string quoted = "\"";
  for (const char c : text)
    quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

/// Runs \p program with \p argument in \p folder, its output and errors into \p log, without a shell (nothing in
/// the names is interpreted); the program's exit code, 127 when it cannot be started, -1 when it did not exit.
int runInFolder(const std::string& program, const std::string& argument, const fs::path& folder, const fs::path& log)
{
  const pid_t child = ::fork();
  if (child < 0)
    return -1;
  if (child == 0) {
    // Only async-signal-safe calls between fork and exec.
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0 || ::chdir(folder.c_str()) != 0 || ::dup2(fd, STDOUT_FILENO) < 0 || ::dup2(fd, STDERR_FILENO) < 0)
      ::_exit(126);
    ::close(fd);
    char* const argv[] = {const_cast<char*>(program.c_str()), const_cast<char*>(argument.c_str()), nullptr};
    ::execvp(argv[0], argv);
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(child, &status, 0) < 0)
    if (errno != EINTR)
      return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Fig. 10 as a table: chosen segments per (size bin, 10° angle bin).
void segmentTable(std::ostringstream& md, const FacadeEvaluation& e, bool best)
{
  std::vector<std::array<int, kAngleBins>> counts(kSizeBinsPercent.size(), std::array<int, kAngleBins>{});
  for (const FacadeComparison& f : e.facades) {
    const FacadeComparison::Choice& c = best ? f.best : f.largest;
    if (c.label == 0)
      continue;
    ++counts[sizeBin(c.frame_share)][std::min(kAngleBins - 1, static_cast<int>(chosenAngle(c) / 10.0))];
  }
  md << "| " << (best ? "best" : "largest") << " segment, size \\ error |";
  angleBinColumns(md);
  for (std::size_t b = 0; b < counts.size(); ++b) {
    md << "| " << sizeBinName(b) << " |";
    for (const int n : counts[b])
      md << " " << n << " |";
    md << "\n";
  }
  md << "\n";
}

void facadeTable(std::ostringstream& md, const DatasetEvaluation& e, bool exact)
{
  const std::string frame = angleFrame(e);
  md << "| method | facades | detected | rate | mean angle, " << frame << (e.metric ? " | mean angle, (u, v, -D)" : "")
     << " | largest: angle | largest: % of facade | best: angle | best: % of facade | labels per detected facade | "
        "planes / frame | ms / frame |\n"
     << "|---|---:|---:|---:|---:|" << (e.metric ? "---:|" : "") << "---:|---:|---:|---:|---:|---:|---:|\n";
  const double frames = static_cast<double>(e.frames.size());
  for (std::size_t m = 0; m < e.methods.size(); ++m) {
    const std::optional<FacadeEvaluation>& f = exact ? e.totals[m].exact : e.totals[m].fitted;
    if (!f)
      continue;
    const long long detected = detectedFacades(*f);
    const FacadeEvaluation::Table4Row largest = f->table4(false), best = f->table4(true);
    md << "| " << e.methods[m] << " | " << f->facades.size() << " | " << detected << " | "
       << percent(f->detectionRate()) << " % | " << fixed(f->meanAngleDeg(), 2) << "° | ";
    if (e.metric)
      md << fixed(f->meanAngleDeg(true), 2) << "° | ";
    md << fixed(largest.mean_angle_deg, 2) << "° | " << fixed(largest.mean_share_percent, 1) << " | "
       << fixed(best.mean_angle_deg, 2) << "° | " << fixed(best.mean_share_percent, 1) << " | "
       << fixed(f->segmentsPerDetectedFacade(), 2) << " | "
       << fixed(static_cast<double>(e.totals[m].planes) / frames, 1) << " | " << fixed(e.totals[m].time_ms / frames, 0)
       << " |\n";
  }
  md << "\n";
}

void confusionRow(std::ostringstream& md, const std::string& name, const ConfusionMatrix& m, const std::string& auc)
{
  md << "| " << name << " | " << fixed(m.backgroundRatePercent(), 2) << " | "
     << fixed(100.0 - m.backgroundRatePercent(), 2) << " | " << fixed(100.0 - m.buildingRatePercent(), 2) << " | "
     << fixed(m.buildingRatePercent(), 2) << " | " << fixed(m.fScore(), 4) << " | " << fixed(100.0 * m.accuracy(), 2)
     << " | " << auc << " |\n";
}

bool anyFacades(const DatasetEvaluation& e)
{
  for (const MethodTotals& t : e.totals)
    if (plotted(t) && !plotted(t)->facades.empty())
      return true;
  return false;
}

/// Writes the data files and plots.gp; false when there is nothing to plot.
bool writePlotFiles(const DatasetEvaluation& e, const fs::path& dir)
{
  std::ostringstream gp;
  gp << "# Draws the report's PNGs from the .dat files beside it: gnuplot plots.gp\n"
     << "set terminal pngcairo size 800,560 font ',11'\n"
     << "set grid\n";
  bool any = false;
  if (e.roc) {
    std::ostringstream dat;
    dat << "# threshold false_positive_rate true_positive_rate\n";
    const std::vector<RocCurve::Point> points = e.roc->points();
    for (std::size_t i = 0; i < points.size(); i += std::max<std::size_t>(1, points.size() / 500))
      dat << points[i].threshold << " " << points[i].false_positive_rate << " " << points[i].true_positive_rate << "\n";
    dat << points.back().threshold << " " << points.back().false_positive_rate << " "
        << points.back().true_positive_rate << "\n";
    writeTextFile((dir / "roc.dat").string(), dat.str());
    gp << "set output 'roc.png'\n"
       << "set title 'ROC of the classifier P(building) over all pixels (Fig. 6)'\n"
       << "set xlabel 'false positive rate'\nset ylabel 'true positive rate'\n"
       << "set xrange [0:1]\nset yrange [0:1]\nset key bottom right\n"
       << "plot 'roc.dat' using 2:3 with lines lw 2 title 'BMA+D, AUC " << fixed(e.roc->auc(), 3) << "', "
       << "x with lines dt 2 lc 'gray' title 'chance'\n"
       << "unset xrange\nunset yrange\n";
    any = true;
  }
  if (anyFacades(e)) {
    std::ostringstream dat;
    dat << "# angle_bin";
    for (const std::string& m : e.methods)
      dat << " " << m;
    dat << "   (% of the labelled facade pixels, " << angleFrame(e) << " angles)\n";
    for (int b = 0; b < kAngleBins; ++b) {
      dat << angleBinName(b);
      for (const MethodTotals& t : e.totals) {
        const auto& f = plotted(t);
        dat << " " << (f && f->angle_pixels > 0 ? 100.0 * f->angle_histogram[b] / f->angle_pixels : 0.0);
      }
      dat << "\n";
    }
    writeTextFile((dir / "angles.dat").string(), dat.str());
    const bool fitted = e.totals.front().fitted.has_value();
    gp << "set output 'angles.png'\n"
       << "set title 'Pixels per angular error, " << angleFrame(e) << ", against the " << (fitted ? "fitted" : "exact")
       << " truth planes (Fig. 8)'\n"
       << "set xlabel 'angle between the labelled plane and the truth facade (deg)'\n"
       << "set ylabel '% of labelled facade pixels'\nset key top right\n"
       << "set style data histograms\nset style histogram clustered gap 1\nset style fill solid 0.85 border -1\n"
       << "plot for [i=2:" << e.methods.size() + 1 << "] 'angles.dat' using i:xtic(1) title word('" << methodWords(e)
       << "', i - 1)\n"
       << "set style data points\n";
    for (const bool best : {false, true}) {
      std::ostringstream seg;
      seg << "# size_percent_of_frame angle_deg, one block per method (" << (best ? "best" : "largest")
          << " segment of each truth facade)\n";
      for (std::size_t m = 0; m < e.totals.size(); ++m) {
        const MethodTotals& t = e.totals[m];
        if (m > 0)
          seg << "\n\n";
        bool wrote = false;
        if (const auto& f = plotted(t))
          for (const FacadeComparison& c : f->facades) {
            const FacadeComparison::Choice& ch = best ? c.best : c.largest;
            if (ch.label != 0) {
              seg << 100.0 * ch.frame_share << " " << chosenAngle(ch) << "\n";
              wrote = true;
            }
          }
        if (!wrote)
          seg << "nan nan\n";  // keeps one block per method for gnuplot's index
      }
      const std::string name = best ? "segments_best" : "segments_largest";
      writeTextFile((dir / (name + ".dat")).string(), seg.str());
      gp << "set output '" << name << ".png'\n"
         << "set title 'Error and size of the " << (best ? "most accurate" : "largest")
         << " segment of each truth facade (Fig. 10)'\n"
         << "set logscale x\nset xlabel 'segment size (% of the frame)'\nset ylabel 'angular error (deg), "
         << angleFrame(e) << "'\nset yrange [0:90]\nset key top right\n"
         << "plot for [i=0:" << e.methods.size() - 1 << "] '" << name
         << ".dat' index i using 1:2 with points pt i + 5 ps 1.2 title word('" << methodWords(e)
         << "', i + 1)\nunset logscale x\nunset yrange\n";
    }
    any = true;
  }
  if (any)
    writeTextFile((dir / "plots.gp").string(), gp.str());
  return any;
}

}  // namespace

/// The ids of every street clutter group together.
std::vector<int> clutterIds()
{
  std::vector<int> ids;
  for (const ClassGroup& g : streetClutterGroups())
    ids.insert(ids.end(), g.ids.begin(), g.ids.end());
  return ids;
}

bool anyRealFrameScores(const DatasetEvaluation& e)
{
  return std::any_of(e.totals.begin(), e.totals.end(),
                     [](const MethodTotals& t) { return t.classes.has_value() || t.truth_disparity.has_value(); });
}

std::string shareOf(long long part, long long whole)
{
  return whole > 0 ? percent(static_cast<double>(part) / static_cast<double>(whole)) : "–";
}

/// The mean of the frames' mask F of method \p m (NaN without any).
double meanMaskF(const DatasetEvaluation& e, std::size_t m)
{
  double sum = 0.0;
  int frames = 0;
  for (const FrameScore& f : e.frames)
    if (m < f.methods.size() && f.methods[m].mask && std::isfinite(f.methods[m].mask->fScore())) {
      sum += f.methods[m].mask->fScore();
      ++frames;
    }
  return frames > 0 ? sum / frames : std::nan("");
}

/// The real-frame measures: per frame, per class and per clutter group, and the planes against the truth disparity.
void realFrameSection(std::ostringstream& md, const DatasetEvaluation& e)
{
  const std::vector<int> clutter = clutterIds();
  md << "## Real frames: building mask, facade labels per class, planes against the truth disparity\n\n"
        "Per frame and method: the mid-level mask's building F, the facade labels in the frame, and on the true "
        "building pixels that have a truth disparity (NAME_disparity_truth.png, e.g. LiDAR) the share given a facade "
        "label and |plane − truth| of the label's plane there (median, 90th percentile). *Clutter labelled*: the "
        "share of the sky, vegetation, vehicle and pole / sign pixels (NAME_classes.png) given a facade label.\n\n"
        "| frame | method | classifier F | mask F | facade labels | building px with truth | labelled | median px | "
        "p90 px | clutter labelled |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const FrameScore& f : e.frames)
    for (std::size_t m = 0; m < f.methods.size() && m < e.methods.size(); ++m) {
      const MethodFrameScore& s = f.methods[m];
      if (!s.mask && !s.classes)
        continue;
      md << "| " << f.name << " | " << e.methods[m] << " | " << (f.classifier ? fixed(f.classifier->fScore(), 3) : "–")
         << " | " << (s.mask ? fixed(s.mask->fScore(), 3) : "–") << " | " << s.planes << " | ";
      if (s.truth_disparity)
        md << s.truth_disparity->pixels << " | " << percent(s.truth_disparity->labelledShare()) << " % | "
           << fixed(s.truth_disparity->quantilePx(0.5), 2) << " | " << fixed(s.truth_disparity->quantilePx(0.9), 2)
           << " | ";
      else
        md << "– | – | – | – | ";
      md << (s.classes ? shareOf(s.classes->facadeLabelledOf(clutter), s.classes->pixelsOf(clutter)) + " %" : "–")
         << " |\n";
    }
  md << "\nOver the frames (pixels pooled; *mean F* is the mean of the frames' mask F):\n\n"
        "| method | mean F | pooled F | facade labels per frame | building px with truth: labelled | median px | "
        "p90 px |";
  for (const ClassGroup& g : streetClutterGroups())
    md << " " << g.name << " labelled |";
  md << " all clutter labelled |\n|---|---:|---:|---:|---:|---:|---:|";
  for (std::size_t g = 0; g <= streetClutterGroups().size(); ++g)
    md << "---:|";
  md << "\n";
  for (std::size_t m = 0; m < e.methods.size(); ++m) {
    const MethodTotals& t = e.totals[m];
    if (!t.classes && !t.mask)
      continue;
    md << "| " << e.methods[m] << " | " << fixed(meanMaskF(e, m), 3) << " | "
       << (t.mask ? fixed(t.mask->fScore(), 3) : "–") << " | "
       << fixed(static_cast<double>(t.planes) / static_cast<double>(e.frames.size()), 1) << " | ";
    if (t.truth_disparity)
      md << percent(t.truth_disparity->labelledShare()) << " % | " << fixed(t.truth_disparity->quantilePx(0.5), 2)
         << " | " << fixed(t.truth_disparity->quantilePx(0.9), 2) << " |";
    else
      md << "– | – | – |";
    for (const ClassGroup& g : streetClutterGroups())
      md << " " << (t.classes ? shareOf(t.classes->facadeLabelledOf(g.ids), t.classes->pixelsOf(g.ids)) + " %" : "–")
         << " |";
    md << " " << (t.classes ? shareOf(t.classes->facadeLabelledOf(clutter), t.classes->pixelsOf(clutter)) + " %" : "–")
       << " |\n";
  }
  // Why the building's truth pixels without a label have none, where every frame says.
  const auto withCauses = [](const MethodTotals& t) {
    return t.truth_disparity && t.truth_disparity->hasBreakdown() && t.truth_disparity->pixels > 0;
  };
  if (std::any_of(e.totals.begin(), e.totals.end(), withCauses)) {
    md << "\nThe building pixels with truth, pooled: labelled, and why the others are not — no disparity in the "
          "segmentation's input (the matcher found none), a disparity but outside the building mask (the "
          "classifier, the mid level), in the mask without a plane:\n\n"
          "| method | building px with truth | labelled | no disparity | outside the mask | in the mask, no plane "
          "|\n|---|---:|---:|---:|---:|---:|\n";
    for (std::size_t m = 0; m < e.methods.size(); ++m) {
      if (!withCauses(e.totals[m]))
        continue;
      const std::optional<TruthDisparityResiduals>& r = e.totals[m].truth_disparity;
      md << "| " << e.methods[m] << " | " << r->pixels << " | " << shareOf(r->labelled, r->pixels) << " % | "
         << shareOf(r->unlabelled_without_disparity, r->pixels) << " % | "
         << shareOf(r->unlabelled_outside_mask, r->pixels) << " % | " << shareOf(r->unlabelled_in_mask, r->pixels)
         << " % |\n";
    }
  }
  // Which clutter got its label from a disparity the planes explain and which inherited it without one (the
  // evaluation adds every frame's classes with its input disparity), and where the frames have a truth disparity,
  // how often the input was wrong where clutter got a label: a table per question, a column per clutter group.
  std::vector<std::pair<std::string, std::vector<int>>> groups;
  for (const ClassGroup& g : streetClutterGroups())
    groups.emplace_back(g.name, g.ids);
  groups.emplace_back("all clutter", clutter);
  const auto groupTable = [&](const std::string& title, const auto& cell) {
    md << "\n" << title << "\n\n| method |";
    for (const auto& g : groups)
      md << " " << g.first << " |";
    md << "\n|---|";
    for (std::size_t g = 0; g < groups.size(); ++g)
      md << "---:|";
    md << "\n";
    for (std::size_t m = 0; m < e.methods.size(); ++m) {
      if (!e.totals[m].classes)
        continue;
      md << "| " << e.methods[m] << " |";
      for (const auto& g : groups)
        md << " " << cell(*e.totals[m].classes, g.second) << " |";
      md << "\n";
    }
  };
  const auto withClasses = [](const MethodTotals& t) { return t.classes.has_value(); };
  if (std::any_of(e.totals.begin(), e.totals.end(), withClasses))
    groupTable(
        "The clutter given a facade label, pooled, by how: % of each group's pixels labelled where the "
        "segmentation's input has a disparity (a plane explains it) / where it has none (a hole the facade "
        "enclosed inherited the label):",
        [](const ClassBreakdown& c, const std::vector<int>& ids) {
          const long long n = c.pixelsOf(ids), without = c.facadeLabelledWithoutDisparityOf(ids);
          return shareOf(c.facadeLabelledOf(ids) - without, n) + " / " + shareOf(without, n) + " %";
        });
  const auto withTruth = [&](const MethodTotals& t) {
    return t.classes && t.classes->facadeLabelledWithTruthOf(clutter) > 0;
  };
  if (std::any_of(e.totals.begin(), e.totals.end(), withTruth))
    groupTable(
        "Of those labelled pixels with a truth disparity (their count): % where the input disparity is "
        "missing or more than " +
            fixed(ClassBreakdown::kTruthErrorPx[0], 0) + " / " + fixed(ClassBreakdown::kTruthErrorPx[1], 0) +
            " px from the truth (the matcher's error put the label there):",
        [](const ClassBreakdown& c, const std::vector<int>& ids) {
          const long long n = c.facadeLabelledWithTruthOf(ids);
          return n > 0 ? std::to_string(n) + ": " + shareOf(c.facadeLabelledOffTruthOf(ids, 0), n) + " / " +
                             shareOf(c.facadeLabelledOffTruthOf(ids, 1), n) + " %"
                       : std::string("–");
        });
  md << "\nPer class, pooled over the frames: % of the class's pixels the classifier calls building (P ≥ "
     << fixed(e.options.probability_threshold, 2)
     << "), and for each method % in its building mask and % given a facade label.\n\n"
        "| class | id | pixels | classifier: building |";
  for (const std::string& method : e.methods)
    md << " " << method << ": mask | " << method << ": facade label |";
  md << "\n|---|---:|---:|---:|";
  for (std::size_t m = 0; m < e.methods.size(); ++m)
    md << "---:|---:|";
  md << "\n";
  const ClassBreakdown* reference = e.classifier_classes ? &*e.classifier_classes : nullptr;
  for (const MethodTotals& t : e.totals)
    if (!reference && t.classes)
      reference = &*t.classes;
  for (int id = 0; reference && id < 256; ++id) {
    const long long n = reference->pixels[static_cast<std::size_t>(id)];
    if (n == 0)
      continue;
    md << "| " << cityscapesName(id) << " | " << id << " | " << n << " | "
       << (e.classifier_classes ? shareOf(e.classifier_classes->called_building[id], n) : "–") << " |";
    for (const MethodTotals& t : e.totals)
      md << " " << (t.classes ? shareOf(t.classes->called_building[id], n) : "–") << " | "
         << (t.classes ? shareOf(t.classes->facade_labelled[id], n) : "–") << " |";
    md << "\n";
  }
  md << "\n";
}

Json classesJson(const std::optional<ClassBreakdown>& c)
{
  if (!c)
    return nullptr;
  Json rows = Json::array();
  for (int id = 0; id < 256; ++id)
    if (c->pixels[static_cast<std::size_t>(id)] > 0)
      rows.push_back(Json{{"id", id},
                          {"name", cityscapesName(id)},
                          {"pixels", c->pixels[id]},
                          {"called_building", c->called_building[id]},
                          {"facade_labelled", c->facade_labelled[id]},
                          {"facade_labelled_without_disparity", c->facade_labelled_without_disparity[id]},
                          {"facade_labelled_with_truth", c->facade_labelled_with_truth[id]},
                          {"facade_labelled_off_truth_1px", c->facade_labelled_off_truth[0][id]},
                          {"facade_labelled_off_truth_3px", c->facade_labelled_off_truth[1][id]}});
  return rows;
}

Json truthDisparityJson(const std::optional<TruthDisparityResiduals>& r)
{
  if (!r)
    return nullptr;
  Json json{{"pixels", r->pixels},
            {"labelled", r->labelled},
            {"labelled_share", number(r->labelledShare())},
            {"median_px", number(r->quantilePx(0.5))},
            {"p90_px", number(r->quantilePx(0.9))}};
  if (r->hasBreakdown()) {
    json["unlabelled_without_disparity"] = r->unlabelled_without_disparity;
    json["unlabelled_outside_mask"] = r->unlabelled_outside_mask;
    json["unlabelled_in_mask"] = r->unlabelled_in_mask;
  }
  return json;
}

std::string reportMarkdown(const DatasetEvaluation& e)
{
  std::ostringstream md;
  const DatasetEvaluationOptions& o = e.options;
  md << "# facade_eval report: " << e.dataset << "\n\n"
     << "- Frames: " << e.frames.size() << "; calibration: " << (e.metric ? "yes (angles in metres)" : "none") << ".\n";
  if (e.model == kTruthProbabilityModel) {
    md << "- P(building): the truth labels (NAME_building.png as 0 / 1), not a classifier: the segmentation alone is "
          "measured.\n";
  } else if (e.folds > 0 && !e.training.empty()) {
    md << "- Classifier: BMA+D, " << e.folds << "-fold cross-validation, trained inside each fold on the other folds' "
       << "frames (" << toString(o.training.variant) << ", " << o.training.weak_count << " rounds, depth "
       << o.training.max_depth << ", " << o.training.samples_per_frame << " samples per frame and model, seed "
       << o.training.seed << ").\n";
  } else if (e.folds > 0) {
    md << "- Classifier: BMA+D, " << e.folds << "-fold cross-validation with the given fold models `" << e.model
       << "` (fold k's model scores the frames of fold k, as when they were trained).\n";
  } else {
    md << "- Classifier: the given model `" << e.model << "`, for every frame.\n";
  }
  md << "- Methods: ";
  for (std::size_t m = 0; m < e.methods.size(); ++m)
    md << (m ? ", " : "") << "`" << e.methods[m] << "`";
  md << " (presets of FacadeSegmenter; `pcl-omps`: IntegralImageNormalEstimation + OrganizedMultiPlaneSegmentation, "
        "`pcl-sac`: iterated SACSegmentationFromNormals, both on the metric cloud, each pixel labelled by its plane's "
        "inliers). Seed "
     << o.seed << ".\n"
     << "- A truth facade is detected when plane labels cover at least " << percent(o.facade.min_coverage)
     << " % of its pixels; a label is one of its segments from " << percent(o.facade.min_segment_share)
     << " % of them. Angles are dihedral angles between plane normals, " << angleFrame(e)
     << (e.metric ? "; the (u, v, -D) column uses depth_scale " + fixed(o.facade.depth_scale, 2) : "")
     << ". Fitted truth planes: RANSAC (" << fixed(o.truth_inlier_px, 2)
     << " px) on each truth facade's valid disparities, as §5.3; exact planes: the synthetic scene's.\n"
     << "- Wall time: " << fixed(e.wall_ms / 1000.0, 1) << " s with " << o.jobs << " job(s).\n"
     << "- Definitions: docs/evaluation.md. These figures come from this dataset, not the paper's.\n\n";

  md << "## Pixel classification (Tables 1 and 3)\n\n";
  if (e.classifier) {
    md << "Row-normalised % of pixels (true class → predicted), building F-score, accuracy and ROC area, over every "
          "labelled pixel of every frame. The classifier's call is P(building) ≥ "
       << fixed(o.probability_threshold, 2) << ".\n\n"
       << "| labels | BG → BG | BG → building | building → BG | building → building | building F | accuracy % | AUC "
          "|\n|---|---:|---:|---:|---:|---:|---:|---:|\n";
    confusionRow(md, "BMA+D classifier", *e.classifier, e.roc ? fixed(e.roc->auc(), 4) : "–");
    for (std::size_t m = 0; m < e.methods.size(); ++m)
      if (e.totals[m].mask)
        confusionRow(md, "mid-level MRF, " + e.methods[m], *e.totals[m].mask, "–");
    md << "\n![ROC](roc.png)\n\n";
  } else {
    md << "Not scored: no frame has building labels.\n\n";
  }

  if (anyFacades(e)) {
    for (const bool exact : {false, true}) {
      bool present = false;
      for (const MethodTotals& t : e.totals)
        present = present || (exact ? t.exact.has_value() : t.fitted.has_value());
      if (!present)
        continue;
      md << "## Facades against the " << (exact ? "exact" : "fitted (RANSAC)") << " truth planes (§5.3, Table 4)\n\n"
         << "Mean angle: over every pixel with a truth facade and a plane label (§5.3's 24.07° measure). Largest / "
            "best: the segment with most of the facade's pixels / the smallest angle, mean angle weighted by its "
            "pixels and mean share of the facade it covers (Table 4).\n\n";
      facadeTable(md, e, exact);
    }
    md << "## Angular error per pixel (Fig. 8)\n\n% of the labelled facade pixels per 10° bin, " << angleFrame(e)
       << ", against the " << (e.totals.front().fitted ? "fitted" : "exact") << " truth planes.\n\n| method |";
    angleBinColumns(md);
    for (std::size_t m = 0; m < e.methods.size(); ++m) {
      const auto& f = plotted(e.totals[m]);
      if (!f)
        continue;
      md << "| " << e.methods[m] << " |";
      for (int b = 0; b < kAngleBins; ++b)
        md << " " << (f->angle_pixels > 0 ? fixed(100.0 * f->angle_histogram[b] / f->angle_pixels, 1) : "–") << " |";
      md << "\n";
    }
    md << "\n![angular error histogram](angles.png)\n\n"
       << "## Segment size and error (Fig. 10)\n\nChosen segments per size (% of the frame) and angular error.\n\n";
    for (std::size_t m = 0; m < e.methods.size(); ++m) {
      const auto& f = plotted(e.totals[m]);
      if (!f)
        continue;
      md << "### " << e.methods[m] << "\n\n";
      segmentTable(md, *f, false);
      segmentTable(md, *f, true);
    }
    md << "![largest segments](segments_largest.png)\n\n![best segments](segments_best.png)\n\n";
  } else {
    md << "## Facades\n\nNot scored: no frame has facade ids (NAME_facades.png).\n\n";
  }

  if (anyRealFrameScores(e) || e.classifier_classes)
    realFrameSection(md, e);

  if (!e.training.empty()) {
    md << "## Training per fold\n\n| fold | frames | samples, image + disparity | samples, image only | features s | "
          "training s |\n|---:|---:|---:|---:|---:|---:|\n";
    for (std::size_t f = 0; f < e.training.size(); ++f) {
      const BmaTrainingStats& s = e.training[f];
      md << "| " << f + 1 << " | " << s.frames << " | " << s.samples_disparity << " | " << s.samples_image << " | "
         << fixed(s.features_ms / 1000.0, 1) << " | " << fixed(s.training_ms / 1000.0, 1) << " |\n";
    }
    md << "\n";
  }
  if (!e.notes.empty()) {
    md << "## Notes\n\n";
    for (const std::string& note : e.notes)
      md << "- " << note << "\n";
    md << "\n";
  }
  md << "## For orientation: the paper's own figures\n\n"
        "From its 141-frame dataset (500×312, onboard disparity, 251 facades), not from these frames: building F "
        "0.7421 (BMA+D) and 0.7773 (mid-level MRF) (Tables 1 and 3); 84 % of facades detected; mean angle "
        "24.07°; Table 4 largest segment 21.97° over 66.57 % of the facade, best segment 13.77° over 53.00 %.\n\n";
  md << "Per frame: frames.csv. Every figure: metrics.json. Plots: plots.gp over the .dat files (gnuplot plots.gp).\n";
  return md.str();
}

std::string metricsJson(const DatasetEvaluation& e)
{
  const DatasetEvaluationOptions& o = e.options;
  Json methods = Json::object();
  for (std::size_t m = 0; m < e.methods.size(); ++m) {
    const MethodTotals& t = e.totals[m];
    const double frames = static_cast<double>(e.frames.size());
    methods[e.methods[m]] = Json{{"mask", confusionJson(t.mask)},
                                 {"fitted", facadesJson(t.fitted)},
                                 {"exact", facadesJson(t.exact)},
                                 {"classes", classesJson(t.classes)},
                                 {"truth_disparity", truthDisparityJson(t.truth_disparity)},
                                 {"mean_mask_f", number(meanMaskF(e, m))},
                                 {"planes_per_frame", t.planes / frames},
                                 {"ms_per_frame", t.time_ms / frames}};
  }
  Json training = Json::array();
  for (const BmaTrainingStats& s : e.training)
    training.push_back(Json{{"frames", s.frames},
                            {"samples_disparity", s.samples_disparity},
                            {"samples_image", s.samples_image},
                            {"features_ms", s.features_ms},
                            {"training_ms", s.training_ms}});
  Json root{{"format", "facade-eval/1"},
            {"dataset", e.dataset},
            {"frames", e.frames.size()},
            {"folds", e.folds},
            {"model", e.model},
            {"methods", e.methods},
            {"angles", e.metric ? "metric" : "uvd"},
            {"seed", o.seed},
            {"min_coverage", o.facade.min_coverage},
            {"min_segment_share", o.facade.min_segment_share},
            {"uvd_depth_scale", o.facade.depth_scale},
            {"truth_inlier_px", o.truth_inlier_px},
            {"probability_threshold", o.probability_threshold},
            {"classifier", confusionJson(e.classifier)},
            {"auc", e.roc ? number(e.roc->auc()) : Json(nullptr)},
            {"classifier_classes", classesJson(e.classifier_classes)},
            {"extra_training", o.extra_training},
            {"results", methods},
            {"training", training},
            {"notes", e.notes},
            {"wall_s", e.wall_ms / 1000.0},
            {"jobs", o.jobs}};
  return root.dump(2) + "\n";
}

std::string framesCsv(const DatasetEvaluation& e)
{
  std::ostringstream csv;
  csv << "frame,fold,classify_ms,classifier_f,auc,method,mask_f,mask_accuracy,planes,facades,detected,"
         "angle_fitted_deg,angle_fitted_uvd_deg,angle_exact_deg,angle_exact_uvd_deg,time_ms,segments_per_facade,"
         "truth_labelled_share,truth_median_px,truth_p90_px,clutter_labelled_share\n";
  const std::vector<int> clutter = clutterIds();
  const auto value = [](double v, int decimals) { return std::isfinite(v) ? fixed(v, decimals) : std::string(); };
  for (const FrameScore& f : e.frames)
    for (std::size_t m = 0; m < f.methods.size(); ++m) {
      const MethodFrameScore& s = f.methods[m];
      const std::optional<FacadeEvaluation>& scored = s.fitted ? s.fitted : s.exact;
      const long long detected = scored ? detectedFacades(*scored) : 0;
      csv << csvField(f.name) << "," << f.fold << "," << fixed(f.classify_ms, 1) << ","
          << (f.classifier ? value(f.classifier->fScore(), 4) : "") << "," << (f.roc ? value(f.roc->auc(), 4) : "")
          << "," << e.methods[m] << "," << (s.mask ? value(s.mask->fScore(), 4) : "") << ","
          << (s.mask ? value(s.mask->accuracy(), 4) : "") << "," << s.planes << ","
          << (scored ? std::to_string(scored->facades.size()) : "") << "," << (scored ? std::to_string(detected) : "")
          << "," << (s.fitted ? value(s.fitted->meanAngleDeg(), 2) : "") << ","
          << (s.fitted ? value(s.fitted->meanAngleDeg(true), 2) : "") << ","
          << (s.exact ? value(s.exact->meanAngleDeg(), 2) : "") << ","
          << (s.exact ? value(s.exact->meanAngleDeg(true), 2) : "") << "," << fixed(s.time_ms, 1) << ","
          << (scored ? value(scored->segmentsPerDetectedFacade(), 3) : "") << ","
          << (s.truth_disparity ? value(s.truth_disparity->labelledShare(), 4) : "") << ","
          << (s.truth_disparity ? value(s.truth_disparity->quantilePx(0.5), 2) : "") << ","
          << (s.truth_disparity ? value(s.truth_disparity->quantilePx(0.9), 2) : "") << ","
          << (s.classes && s.classes->pixelsOf(clutter) > 0
                  ? value(static_cast<double>(s.classes->facadeLabelledOf(clutter)) /
                              static_cast<double>(s.classes->pixelsOf(clutter)),
                          4)
                  : "")
          << "\n";
    }
  return csv.str();
}

std::vector<std::string> writeEvaluationReport(const DatasetEvaluation& evaluation, const std::string& folder,
                                               const EvaluationReportOptions& options)
{
  const fs::path target(folder);
  std::error_code ec;
  if (fs::exists(target, ec) && !(fs::is_directory(target, ec) && fs::is_empty(target, ec)))
    throw IoError(folder + ": exists and is not an empty folder; the report goes into a new or empty one");
  fs::create_directories(target, ec);
  if (!fs::is_directory(target, ec))
    throw IoError(folder + ": cannot create the report folder" + (ec ? ": " + ec.message() : std::string()));
  std::vector<std::string> warnings;
  writeTextFile((target / "report.md").string(), reportMarkdown(evaluation));
  writeTextFile((target / "metrics.json").string(), metricsJson(evaluation));
  writeTextFile((target / "frames.csv").string(), framesCsv(evaluation));
  if (writePlotFiles(evaluation, target) && options.plots) {
    const int code =
        runInFolder(options.gnuplot, "plots.gp", fs::absolute(target), fs::absolute(target / "gnuplot.log"));
    if (code == 0) {
      fs::remove(target / "gnuplot.log", ec);
    } else if (code == 127) {
      warnings.push_back(options.gnuplot +
                         " not found: the plots were not drawn (install gnuplot-nox, then run gnuplot plots.gp in " +
                         folder + ")");
      fs::remove(target / "gnuplot.log", ec);
    } else {
      warnings.push_back(options.gnuplot + " failed on plots.gp (exit " + std::to_string(code) +
                         "): see gnuplot.log in " + folder);
    }
  }
  return warnings;
}

}  // namespace facade
