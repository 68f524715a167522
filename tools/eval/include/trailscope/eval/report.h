// The report of `trailscope eval`: tables (the paper's Table 2 layout and one table per metric
// family), written as report.md, CSV (one file per table) and report.json, plus PNG plots.
#pragma once

#include <string>
#include <vector>

#include "trailscope/eval/evaluation_runner.h"
#include "trailscope/eval/report_table.h"

namespace trailscope::eval {

struct ReportTables {
  Table table2;  // sequence, keyframes, hit % per config (keyframes, mean ± std over seeds)
  Table
      trail_success;  // per sequence (and "overall") × config × frame set: hits, aligned, baseline
  Table trajectory;   // configs with a depth source: ATE, RPE, tracking loss
  Table ground;       // ground plane / pitch error, obstacle IoU
  Table validator;    // precision / recall of `compromised` against wrong hypotheses
  Table speed;        // serial pass: per node mean / p95 ms, fps
  Table runs;         // every run: status, wall time, error
  // Closed loop (`flights:`): per scenario × config the distance flown (mean ± std over its
  // flights, world and graph seeds together) and the flights that reached the end; one row a
  // flight.
  Table closed_loop;
  Table flights;
  // The tables in report order, with the CSV file stem of each.
  std::vector<std::pair<std::string, const Table*>> All() const;
};

// Builds every table from the evaluation's results (mean ± std over seeds, sample std).
ReportTables BuildReportTables(const EvaluationResult& result);

// Writes report.md, report.json, <table>.csv and plots/*.png into `dir`. Returns the paths of the
// files written. Throws std::runtime_error when a file cannot be written.
std::vector<std::string> WriteReport(const EvaluationResult& result, const std::string& dir);

}  // namespace trailscope::eval
