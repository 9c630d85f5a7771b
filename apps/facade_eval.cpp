// facade_eval: §5's experiments over a dataset folder (k-fold cross-validation or a given model, both presets, the
// PCL baselines) → a report folder (report.md, metrics.json, frames.csv, PNG plots).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "app_common.h"
#include "facade/dataset_evaluation.h"
#include "facade/errors.h"
#include "facade/evaluation_report.h"
#include "output_set.h"

namespace po = boost::program_options;

namespace {

constexpr const char* kUsage =
    "facade_eval: evaluates the whole chain on a dataset folder as the paper's §5 does: the BMA+D classifier by\n"
    "k-fold cross-validation (trained inside each fold) or a given model, FacadeSegmenter under each preset, and\n"
    "PCL's plane segmentations on the same frames; writes report.md, metrics.json, frames.csv and PNG plots.\n"
    "usage: facade_eval --dataset DIR --out DIR [--folds K [--extra-training DIR]... [--save-fold-models DIR] |\n"
    "                   --fold-models DIR | --model M | --truth-probability]\n"
    "                   [--presets paper,default] [--no-baselines]\n"
    "                   [--min-coverage C] [--seed N] [--jobs N] [--no-plots] [training flags of facade_train]";

std::string duration(double seconds)
{
  const long s = std::lround(seconds);
  std::ostringstream out;
  if (s >= 60)
    out << s / 60 << " min " << s % 60 << " s";
  else
    out << s << " s";
  return out.str();
}

/// "training 2/6, about 3 min 10 s left" on one self-overwriting line of stderr; the estimate is the stage's.
class ProgressLine
{
public:
  void operator()(const std::string& stage, int done, int total)
  {
    const auto now = std::chrono::steady_clock::now();
    if (stage != stage_) {
      stage_ = stage;
      stage_start_ = last_;
    }
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - stage_start_).count();
    // On a terminal one line overwrites itself; in a log, a line per tenth of the stage.
    if (!tty_ && done < total && (done * 10 / total) == ((done - 1) * 10 / total))
      return;
    std::fprintf(stderr, tty_ ? "\rfacade_eval: %s %d/%d" : "facade_eval: %s %d/%d", stage.c_str(), done, total);
    if (done < total)
      std::fprintf(stderr, ", about %s left for this stage%s", duration(elapsed / done * (total - done)).c_str(),
                   tty_ ? "      " : "\n");
    else
      std::fprintf(stderr, ", done in %s                          \n", duration(elapsed).c_str());
    std::fflush(stderr);
  }

private:
  bool tty_ = ::isatty(::fileno(stderr)) != 0;
  std::string stage_;
  std::chrono::steady_clock::time_point stage_start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_ = stage_start_;
};

/// \p value with 6 significant digits ("0.05", not 0.050000000000000003), for --help.
std::string shortest(double value)
{
  std::ostringstream out;
  out << value;
  return out.str();
}

/// "a,b{k=v;k=v},c" → a, b{k=v;k=v}, c: commas inside braces do not split.
std::vector<std::string> splitList(const std::string& text)
{
  std::vector<std::string> items;
  std::string item;
  int depth = 0;
  for (const char c : text) {
    depth += c == '{' ? 1 : c == '}' ? -1 : 0;
    if (c == ',' && depth == 0) {
      if (!item.empty())
        items.push_back(item);
      item.clear();
    } else {
      item += c;
    }
  }
  if (!item.empty())
    items.push_back(item);
  return items;
}

std::string figure(double value, int decimals)
{
  if (!std::isfinite(value))
    return "–";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(decimals);
  out << value;
  return out.str();
}

std::string foldModelPath(const std::string& folder, std::size_t fold)
{
  return (std::filesystem::path(folder) / ("fold_" + std::to_string(fold + 1) + ".yml")).string();
}

/// Each fold's model as DIR/fold_K.yml; fold files beyond the last (of an earlier run with more folds) are removed,
/// so that the folder holds these folds only.
void saveFoldModels(const std::vector<facade::BmaClassifier>& models, const std::string& folder)
{
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error)
    throw facade::IoError(folder + ": cannot create the folder for the fold models: " + error.message());
  for (std::size_t k = 0; k < models.size(); ++k)
    models[k].save(foldModelPath(folder, k));
  for (std::size_t k = models.size(); std::filesystem::exists(foldModelPath(folder, k)); ++k)
    std::filesystem::remove(foldModelPath(folder, k));
}

/// DIR/fold_1.yml, fold_2.yml, ... up to the first missing one.
std::vector<facade::BmaClassifier> loadFoldModels(const std::string& folder)
{
  std::vector<facade::BmaClassifier> models;
  for (std::size_t k = 0; std::filesystem::exists(foldModelPath(folder, k)); ++k)
    models.push_back(facade::BmaClassifier::load(foldModelPath(folder, k)));
  if (models.empty())
    throw facade::InputError(foldModelPath(folder, 0) + ": no such file (the fold models of --save-fold-models)");
  return models;
}

int run(int argc, char** argv)
{
  const facade::DatasetEvaluationOptions defaults;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  po::options_description options("options");
  options.add_options()                                                                                           //
      ("help,h", "print this help")                                                                               //
      ("dataset", po::value<std::string>()->required(), "dataset folder (docs/dataset.md)")                       //
      ("out", po::value<std::string>()->required(), "report folder to write (replaced if it holds a report)")     //
      ("folds", po::value<int>()->default_value(defaults.folds), "k of k-fold cross-validation")                  //
      ("model", po::value<std::string>(), "evaluate this model file on every frame instead of cross-validating")  //
      ("save-fold-models", po::value<std::string>(),
       "with the folds trained here: also write each fold's model to DIR/fold_K.yml (K = 1, 2, ...)")  //
      ("fold-models", po::value<std::string>(),
       "cross-validate with the fold models a --save-fold-models run wrote to DIR instead of training them (the "
       "same figures for the same dataset; e.g. to score other presets)")                                     //
      ("truth-probability", "P(building) = the truth labels: measure the segmentation without a classifier")  //
      ("extra-training", po::value<std::vector<std::string>>()->composing(),
       "a dataset folder every fold's classifier also trains on (never tested on); repeatable")  //
      ("classify-level", po::value<int>()->default_value(0),
       "score P(building) once per aggregate of this intensity level, at its member nearest the centroid (0: every "
       "pixel; the segmenter's classify_level)")  //
      ("frame-weight", po::value<double>()->default_value(1.0),
       "with --extra-training: each training frame of DIR draws this many times the samples of an extra frame")  //
      ("presets", po::value<std::string>()->default_value("paper,default"),
       "FacadeSegmenter presets to score, each 'paper', 'default' or a preset with fields changed, e.g. "
       "'default{merge_coplanar=0;labeler.gamma_mid=2}' (keys: FacadeSegmenter::Options::set)")      //
      ("no-baselines", "skip PCL's OrganizedMultiPlaneSegmentation and SACSegmentationFromNormals")  //
      ("min-coverage",
       po::value<double>()->default_value(defaults.facade.min_coverage, shortest(defaults.facade.min_coverage)),
       "a facade is detected when plane labels cover this share of its pixels")  //
      ("uvd-depth-scale", po::value<double>()->default_value(defaults.facade.depth_scale),
       "k of the (u, v, -k·D) angles reported beside the metric ones")                                          //
      ("seed", po::value<unsigned>()->default_value(defaults.seed), "candidate sampling and truth-plane seed")  //
      ("jobs", po::value<int>()->default_value(static_cast<int>(cores)), "folds / frames processed at once")    //
      ("no-plots", "write the plot data and plots.gp but do not run gnuplot");
  facade::app::addTrainingOptions(options);
  po::variables_map vm;
  if (!facade::app::parse(argc, argv, options, kUsage, vm))
    return facade::app::kOk;

  facade::DatasetEvaluationOptions eval;
  eval.folds = vm["folds"].as<int>();
  eval.presets = splitList(vm["presets"].as<std::string>());
  eval.frame_weight = vm["frame-weight"].as<double>();
  eval.classify_level = vm["classify-level"].as<int>();
  eval.baselines = vm.count("no-baselines") == 0;
  eval.facade.min_coverage = vm["min-coverage"].as<double>();
  eval.facade.depth_scale = vm["uvd-depth-scale"].as<double>();
  eval.seed = vm["seed"].as<unsigned>();
  eval.jobs = vm["jobs"].as<int>();
  eval.training = facade::app::trainingOptions(vm);
  if (vm.count("extra-training"))
    eval.extra_training = vm["extra-training"].as<std::vector<std::string>>();
  try {
    eval.validate();
  } catch (const facade::InputError& e) {
    throw facade::app::UsageError(e.what());
  }
  if (vm.count("model") && !vm["folds"].defaulted())
    throw facade::app::UsageError("--folds and --model exclude each other");
  if (vm.count("truth-probability") && (vm.count("model") || !vm["folds"].defaulted() || vm.count("extra-training")))
    throw facade::app::UsageError("--truth-probability excludes --model, --folds and --extra-training");
  if (vm.count("model") && vm.count("extra-training"))
    throw facade::app::UsageError("--extra-training trains the folds' classifiers; --model uses a trained one");
  if (vm.count("fold-models") && (vm.count("model") || vm.count("truth-probability") || vm.count("extra-training") ||
                                  vm.count("save-fold-models")))
    throw facade::app::UsageError(
        "--fold-models gives the folds' classifiers: it excludes --model, --truth-probability, --extra-training and "
        "--save-fold-models");
  if (vm.count("save-fold-models") && (vm.count("model") || vm.count("truth-probability")))
    throw facade::app::UsageError(
        "--save-fold-models writes the models the folds train: not with --model or "
        "--truth-probability");

  // The report is an output set, begun now: a folder that cannot take it is refused before the evaluation, and a
  // run that fails leaves the previous report as it was.
  const std::string out = vm["out"].as<std::string>();
  facade::app::OutputSet outputs(out);
  const facade::Dataset dataset = facade::Dataset::load(vm["dataset"].as<std::string>());
  ProgressLine line;
  const facade::EvaluationProgress progress = [&](const std::string& stage, int done, int total) {
    line(stage, done, total);
  };
  facade::DatasetEvaluation evaluation;
  if (vm.count("truth-probability")) {
    evaluation = facade::evaluateWithTruthProbability(dataset, eval, progress);
  } else if (vm.count("model")) {
    const std::string path = vm["model"].as<std::string>();
    const facade::BmaClassifier classifier = facade::BmaClassifier::load(path);
    evaluation = facade::evaluateWithModel(dataset, classifier, path, eval, progress);
  } else if (vm.count("fold-models")) {
    const std::string folder = vm["fold-models"].as<std::string>();
    const std::vector<facade::BmaClassifier> models = loadFoldModels(folder);
    if (!vm["folds"].defaulted() && static_cast<std::size_t>(eval.folds) != models.size())
      throw facade::InputError(folder + ": holds " + std::to_string(models.size()) + " fold models, --folds says " +
                               std::to_string(eval.folds));
    evaluation = facade::evaluateWithFoldModels(dataset, models, folder, eval, progress);
  } else {
    std::cerr << "facade_eval: " << dataset.frames.size() << " frames, " << eval.folds << "-fold cross-validation, "
              << eval.jobs << " job(s)\n";
    evaluation = facade::crossValidate(dataset, eval, progress);
    if (vm.count("save-fold-models"))
      saveFoldModels(evaluation.fold_models, vm["save-fold-models"].as<std::string>());
  }
  facade::EvaluationReportOptions report;
  report.plots = vm.count("no-plots") == 0;
  const std::vector<std::string> warnings = facade::writeEvaluationReport(evaluation, outputs.staging(), report);
  outputs.commit();
  for (std::string warning : warnings) {
    // The warnings name the folder the report was written in: the temporary one, now --out.
    for (std::size_t at; (at = warning.find(outputs.staging())) != std::string::npos;)
      warning.replace(at, outputs.staging().size(), out);
    std::cerr << "facade_eval: warning: " << warning << "\n";
  }

  std::cerr << "facade_eval: " << evaluation.frames.size() << " frames in " << duration(evaluation.wall_ms / 1000.0)
            << " → " << out << "/report.md\n";
  if (evaluation.classifier)
    std::cerr << "  BMA+D classifier: building F " << figure(evaluation.classifier->fScore(), 3) << ", AUC "
              << figure(evaluation.roc->auc(), 3) << "\n";
  for (std::size_t m = 0; m < evaluation.methods.size(); ++m) {
    const facade::MethodTotals& t = evaluation.totals[m];
    std::cerr << "  " << evaluation.methods[m] << ":";
    if (t.mask)
      std::cerr << " mask F " << figure(t.mask->fScore(), 3) << ";";
    if (const auto& f = t.fitted ? t.fitted : t.exact)
      std::cerr << " detected " << figure(100.0 * f->detectionRate(), 1) << " %, mean angle "
                << figure(f->meanAngleDeg(), 2) << "° (" << (t.fitted ? "fitted" : "exact") << " truth)";
    std::cerr << "\n";
  }
  return facade::app::kOk;
}

}  // namespace

int main(int argc, char** argv)
{
  return facade::app::run("facade_eval", [&] { return run(argc, argv); });
}
