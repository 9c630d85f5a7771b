#pragma once
/// \file evaluation_report.h
/// \brief The report folder of a DatasetEvaluation: report.md (the paper's Tables 1, 3 and 4 and Figs. 6, 8 and 10
/// in the form this project computes them, docs/evaluation.md), metrics.json, frames.csv, and PNG plots drawn by
/// gnuplot from the data files and script kept beside them.

#include <string>
#include <vector>

#include "facade/dataset_evaluation.h"

namespace facade {

struct EvaluationReportOptions
{
  bool plots = true;                ///< run gnuplot on plots.gp (the data and the script are written either way)
  std::string gnuplot = "gnuplot";  ///< the program, looked up on PATH and run without a shell (fork and exec)
};

/// \brief Writes the report into \p folder (created when missing; it must be absent or empty, else
/// facade::IoError): report.md, metrics.json, frames.csv, the plot data, plots.gp and, when gnuplot runs, the PNGs.
/// Returns warnings (for example "gnuplot not found: the plots were not drawn"); facade::IoError when a file cannot
/// be written, leaving what was written so far. facade_eval writes it into a temporary folder that then takes the
/// place of --out as a whole (docs/design.md, "Output folders as sets").
std::vector<std::string> writeEvaluationReport(const DatasetEvaluation& evaluation, const std::string& folder,
                                               const EvaluationReportOptions& options = {});

/// \brief The markdown of report.md (image links to the PNGs of the same folder).
std::string reportMarkdown(const DatasetEvaluation& evaluation);

/// \brief The content of metrics.json ("facade-eval/1").
std::string metricsJson(const DatasetEvaluation& evaluation);

/// \brief The content of frames.csv: one row per frame and method.
std::string framesCsv(const DatasetEvaluation& evaluation);

}  // namespace facade
