// The report of `trailscope eval` (report.h).
#include "trailscope/eval/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "trailscope/eval/bar_chart.h"
#include "trailscope/eval/csv_table_writer.h"
#include "trailscope/eval/json_table_writer.h"
#include "trailscope/eval/markdown_table_writer.h"
#include "trailscope/eval/plot_canvas.h"
#include "trailscope/eval/run_masks.h"
#include "trailscope/eval/statistics.h"
#include "trailscope/eval/timing_plot.h"
#include "trailscope/eval/trajectory_plot.h"
#include "trailscope/records/json_writer.h"
#include "trailscope/trailsim/sequence_reader.h"

namespace trailscope::eval {
namespace {

namespace fs = std::filesystem;

// Example strip: hits and misses per config row, tiles this wide.
constexpr int kExampleTileWidth = 320;
constexpr int kExamplesPerKind = 2;

// A cell over the seeds' values: mean ± std, or the plain value when the evaluation has one seed
// (a std of one value is undefined, and "x ± n/a" reads as a missing number).
TableCell SeedsCell(const std::vector<double>& v, int decimals, bool one_seed) {
  const MeanStd m = ComputeMeanStd(v);
  if (m.count == 0) return TableCell();
  if (one_seed) return TableCell::Number(m.mean, decimals);
  return TableCell::MeanStd(m.mean, m.std, decimals);
}

// The ok runs of (sequence, config), seed order.
std::vector<const RunResult*> RunsOf(const EvaluationResult& r, int s, int c) {
  std::vector<const RunResult*> out;
  for (const auto& run : r.runs)
    if (run.sequence == s && run.config == c && run.ok) out.push_back(&run);
  return out;
}

const TrailSuccessSummary& Pick(const RunMetrics& m, bool keyframes, bool baseline) {
  return baseline ? (keyframes ? m.baseline_keyframes : m.baseline_all)
                  : (keyframes ? m.trail_keyframes : m.trail_all);
}

double Percent(double rate, int denominator) { return denominator > 0 ? 100.0 * rate : NAN; }

// The configs that are contenders (`configs:`), and the baselines of `baselines:`.
std::vector<int> Contenders(const EvalSpec& spec) {
  std::vector<int> out;
  for (size_t c = 0; c < spec.configs.size(); ++c)
    if (!spec.configs[c].baseline) out.push_back(static_cast<int>(c));
  return out;
}
std::vector<int> BaselineConfigs(const EvalSpec& spec) {
  std::vector<int> out;
  for (size_t c = 0; c < spec.configs.size(); ++c)
    if (spec.configs[c].baseline) out.push_back(static_cast<int>(c));
  return out;
}

// The sequences config c ran on (ok runs with trail ground truth).
std::set<int> SequencesOf(const EvaluationResult& r, int c) {
  std::set<int> out;
  for (const auto& run : r.runs)
    if (run.config == c && run.ok && run.metrics.has_trail) out.insert(run.sequence);
  return out;
}

// Hit rate (%) per seed of config c's hypotheses (or of the fixed region scored in its runs),
// pooled over `sequences` (sum of hits / sum of positives).
std::vector<double> PooledHitRates(const EvaluationResult& r, int c, bool keyframes,
                                   bool fixed_region, const std::set<int>& sequences) {
  std::vector<double> out;
  for (int seed : r.spec.seeds) {
    int hits = 0, positives = 0;
    for (const auto& run : r.runs) {
      if (run.config != c || run.seed != seed || !run.ok || !run.metrics.has_trail ||
          !sequences.count(run.sequence))
        continue;
      const auto& t = Pick(run.metrics, keyframes, fixed_region);
      hits += t.hits;
      positives += t.positive_frames;
    }
    if (positives > 0) out.push_back(100.0 * hits / positives);
  }
  return out;
}

// Hit rate (%) per seed of config c on sequence s (or of the fixed region in those runs).
std::vector<double> HitRates(const EvaluationResult& r, int s, int c, bool keyframes,
                             bool fixed_region) {
  std::vector<double> out;
  for (auto* run : RunsOf(r, s, c)) {
    if (!run->metrics.has_trail) continue;
    const auto& t = Pick(run->metrics, keyframes, fixed_region);
    out.push_back(Percent(t.hit_rate, t.positive_frames));
  }
  return out;
}

// The fixed region does not depend on the config: its hit rates on sequence s come from the first
// config (contender or baseline) that ran there.
std::vector<double> FixedRegionHitRates(const EvaluationResult& r, int s, bool keyframes) {
  for (size_t c = 0; c < r.spec.configs.size(); ++c) {
    std::vector<double> v = HitRates(r, s, static_cast<int>(c), keyframes, true);
    if (!v.empty()) return v;
  }
  return {};
}

// The fixed region's hit rate (%) per seed pooled over `sequences`, each scored in the runs of the
// first config that ran there with that seed.
std::vector<double> PooledFixedRegion(const EvaluationResult& r, bool keyframes,
                                      const std::set<int>& sequences) {
  std::vector<double> out;
  for (int seed : r.spec.seeds) {
    int hits = 0, positives = 0;
    for (int s : sequences)
      for (size_t c = 0; c < r.spec.configs.size(); ++c) {
        const RunResult* found = nullptr;
        for (auto* run : RunsOf(r, s, static_cast<int>(c)))
          if (run->seed == seed && run->metrics.has_trail) found = run;
        if (!found) continue;
        const auto& t = Pick(found->metrics, keyframes, true);
        hits += t.hits;
        positives += t.positive_frames;
        break;
      }
    if (positives > 0) out.push_back(100.0 * hits / positives);
  }
  return out;
}

const char* kFixedRegion = "fixed region";
std::string BaselineColumn(const std::string& name, const std::string& unit) {
  return "baseline " + name + " " + unit;
}

cv::Mat ExampleTile(const PreparedSequence& seq, const RunResult& run,
                    const TrailFrameEvaluation& e, const std::string& label) {
  const trailsim::SequenceReader reader(seq.dir);
  cv::Mat bgr = reader.load_bgr(static_cast<int>(e.seq));
  const cv::Mat gt = reader.load_trail_mask(static_cast<int>(e.seq));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(gt.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  const int thick = std::max(1, bgr.cols / 200);
  cv::drawContours(bgr, contours, -1, cv::Scalar(0, 220, 255), thick);  // ground truth: yellow
  const std::string mask_path = TrailMaskPath(run.dir, e.seq);
  const cv::Scalar colour = e.hypothesis.hit ? cv::Scalar(0, 200, 0) : cv::Scalar(0, 0, 255);
  if (!e.hypothesis.hypothesis_empty && fs::exists(mask_path)) {
    cv::Mat h = ReadMask(mask_path);
    if (h.size() == bgr.size()) {
      cv::Mat tint(bgr.size(), bgr.type(), colour);
      cv::Mat blended;
      cv::addWeighted(bgr, 0.65, tint, 0.35, 0, blended);
      blended.copyTo(bgr, h);
      contours.clear();
      cv::findContours(h.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
      cv::drawContours(bgr, contours, -1, colour, thick + 1);
    }
  }
  cv::Mat tile;
  const double scale = static_cast<double>(kExampleTileWidth) / bgr.cols;
  cv::resize(bgr, tile, cv::Size(kExampleTileWidth, static_cast<int>(bgr.rows * scale)), 0, 0,
             cv::INTER_AREA);
  cv::Mat out(tile.rows + 40, tile.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  tile.copyTo(out(cv::Rect(0, 40, tile.cols, tile.rows)));
  cv::putText(out, label, cv::Point(4, 16), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  char buf[96];
  std::snprintf(buf, sizeof(buf), "frame %lld: %s (%.0f%% inside)", static_cast<long long>(e.seq),
                e.hypothesis.hypothesis_empty ? "MISS, no hypothesis"
                : e.hypothesis.hit            ? "HIT"
                                              : "MISS",
                100.0 * e.hypothesis.inside_fraction);
  cv::putText(out, buf, cv::Point(4, 34), cv::FONT_HERSHEY_SIMPLEX, 0.45, colour * 0.8, 1,
              cv::LINE_AA);
  return out;
}

// Rows of hits then misses of the first sequence with trail ground truth, one row per config.
cv::Mat ExampleStrip(const EvaluationResult& r) {
  std::vector<cv::Mat> rows;
  for (int c : Contenders(r.spec)) {
    // Candidates over every sequence (first seed): hits, misses with a hypothesis in the wrong
    // place, and (only when there are none of those) misses without a hypothesis.
    using Example = std::pair<const RunResult*, const TrailFrameEvaluation*>;
    std::vector<Example> all_hits, wrong_place, empty;
    for (const auto& x : r.runs) {
      if (x.config != c || !x.ok || !x.metrics.has_trail || x.seed != r.spec.seeds.front())
        continue;
      for (const auto& e : x.metrics.trail_frames) {
        if (e.hypothesis.negative) continue;
        if (e.hypothesis.hit)
          all_hits.push_back({&x, &e});
        else
          (e.hypothesis.hypothesis_empty ? empty : wrong_place).push_back({&x, &e});
      }
    }
    const std::vector<Example>& all_misses = wrong_place.empty() ? empty : wrong_place;
    // Spread the picks over the list: the centres of kExamplesPerKind equal parts.
    auto spread = [](const std::vector<Example>& list) {
      std::vector<Example> out;
      for (int k = 0; k < kExamplesPerKind && !list.empty(); ++k) {
        const size_t idx = (list.size() * (2 * k + 1)) / (2 * kExamplesPerKind);
        if (out.empty() || out.back().second != list[idx].second) out.push_back(list[idx]);
      }
      return out;
    };
    std::vector<cv::Mat> tiles;
    for (const std::vector<Example>* list :
         std::initializer_list<const std::vector<Example>*>{&all_hits, &all_misses})
      for (const auto& [run, e] : spread(*list)) {
        const auto& seq = r.sequences[run->sequence];
        tiles.push_back(ExampleTile(seq, *run, *e,
                                    r.spec.configs[c].name + " on " + seq.spec.name + ", seed " +
                                        std::to_string(run->seed)));
      }
    if (tiles.empty()) continue;
    while (tiles.size() < 2 * kExamplesPerKind)
      tiles.push_back(cv::Mat(tiles[0].size(), CV_8UC3, cv::Scalar(255, 255, 255)));
    cv::Mat row;
    cv::hconcat(tiles, row);
    rows.push_back(row);
  }
  if (rows.empty()) return {};
  int width = 0;
  for (auto& row : rows) width = std::max(width, row.cols);
  for (auto& row : rows)
    if (row.cols < width)
      cv::copyMakeBorder(row, row, 0, 0, 0, width - row.cols, cv::BORDER_CONSTANT,
                         cv::Scalar(255, 255, 255));
  cv::Mat strip;
  cv::vconcat(rows, strip);
  cv::Mat header(36, strip.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(header,
              "Example frames: yellow = ground-truth trail, green = hypothesis that is a hit, "
              "red = a miss",
              cv::Point(6, 24), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  cv::vconcat(header, strip, strip);
  return strip;
}

}  // namespace

std::vector<std::pair<std::string, const Table*>> ReportTables::All() const {
  return {{"table2", &table2},
          {"closed_loop", &closed_loop},
          {"trail_success", &trail_success},
          {"trajectory", &trajectory},
          {"ground", &ground},
          {"validator", &validator},
          {"speed", &speed},
          {"runs", &runs},
          {"flights", &flights}};
}

ReportTables BuildReportTables(const EvaluationResult& r) {
  ReportTables t;
  const auto& configs = r.spec.configs;
  const int nseq = static_cast<int>(r.sequences.size());
  const int ncfg = static_cast<int>(configs.size());

  const std::vector<int> contenders = Contenders(r.spec), baselines = BaselineConfigs(r.spec);
  const bool one_seed = r.spec.seeds.size() == 1;
  auto MS = [one_seed](const std::vector<double>& v, int decimals) {
    return SeedsCell(v, decimals, one_seed);
  };
  // Table 2: the paper's layout (sequence, keyframes, one success % column per config), then the
  // baselines: the fixed region and the eval file's `baselines:`.
  t.table2.title =
      one_seed ? "Trail success on keyframes, % (seed " + std::to_string(r.spec.seeds.front()) + ")"
               : "Trail success on keyframes, % (mean ± std over " +
                     std::to_string(r.spec.seeds.size()) + " seeds)";
  t.table2.columns = {"sequence", "keyframes"};
  for (int c : contenders) t.table2.columns.push_back(configs[c].name + " %");
  t.table2.columns.push_back(BaselineColumn(kFixedRegion, "%"));
  for (int b : baselines) t.table2.columns.push_back(BaselineColumn(configs[b].name, "%"));
  for (int s = 0; s < nseq; ++s) {
    if (!r.sequences[s].available || !r.sequences[s].has_trail_gt) continue;
    std::vector<TableCell> row = {TableCell::Text(r.sequences[s].spec.name), TableCell()};
    for (int c = 0; c < ncfg && row[1].kind() == TableCell::Kind::kEmpty; ++c)
      for (auto* run : RunsOf(r, s, c))
        if (run->metrics.has_trail) {
          row[1] = TableCell::Integer(run->metrics.trail_keyframes.frames);
          break;
        }
    for (int c : contenders) row.push_back(MS(HitRates(r, s, c, true, false), 1));
    row.push_back(MS(FixedRegionHitRates(r, s, true), 1));
    for (int b : baselines) row.push_back(MS(HitRates(r, s, b, true, false), 1));
    t.table2.AddRow(row);
  }
  {
    // Pooled over every sequence with trail ground truth that some contender ran on.
    std::set<int> pooled;
    for (int c : contenders)
      for (int s : SequencesOf(r, c)) pooled.insert(s);
    std::vector<TableCell> row = {TableCell::Text("overall"), TableCell()};
    for (int c : contenders)
      row.push_back(MS(PooledHitRates(r, c, true, false, SequencesOf(r, c)), 1));
    row.push_back(MS(PooledFixedRegion(r, true, pooled), 1));
    for (int b : baselines) row.push_back(MS(PooledHitRates(r, b, true, false, pooled), 1));
    t.table2.AddRow(row);
  }

  // Trail success, both frame sets, with aligned and the baselines beside.
  t.trail_success.title = std::string("Trail success: hits, aligned and the baselines (% , ") +
                          (one_seed ? "one seed" : "mean ± std") +
                          "; baselines on the same sequences, frames and seeds)";
  t.trail_success.columns = {"sequence",
                             "config",
                             "frames",
                             "positive",
                             "hit %",
                             "aligned %",
                             BaselineColumn(kFixedRegion, "hit %")};
  for (int b : baselines)
    t.trail_success.columns.push_back(BaselineColumn(configs[b].name, "hit %"));
  t.trail_success.columns.push_back("false positives");
  t.trail_success.columns.push_back("seeds");
  for (bool keyframes : {true, false}) {
    for (int s = 0; s <= nseq; ++s) {
      const bool overall = s == nseq;
      if (!overall && (!r.sequences[s].available || !r.sequences[s].has_trail_gt)) continue;
      for (int c : contenders) {
        std::vector<double> hit, aligned, fixed, fp;
        std::vector<std::vector<double>> base(baselines.size());
        int positive = 0, seeds = 0;
        if (overall) {
          const std::set<int> mine = SequencesOf(r, c);
          hit = PooledHitRates(r, c, keyframes, false, mine);
          fixed = PooledHitRates(r, c, keyframes, true, mine);
          for (size_t k = 0; k < baselines.size(); ++k)
            base[k] = PooledHitRates(r, baselines[k], keyframes, false, mine);
          for (const auto& run : r.runs)
            if (run.config == c && run.ok && run.metrics.has_trail && run.seed == r.spec.seeds[0])
              positive += Pick(run.metrics, keyframes, false).positive_frames;
          seeds = static_cast<int>(hit.size());
        } else {
          for (auto* run : RunsOf(r, s, c)) {
            if (!run->metrics.has_trail) continue;
            const auto& h = Pick(run->metrics, keyframes, false);
            const auto& f = Pick(run->metrics, keyframes, true);
            hit.push_back(Percent(h.hit_rate, h.positive_frames));
            aligned.push_back(Percent(h.aligned_rate, h.alignment_judged));
            fixed.push_back(Percent(f.hit_rate, f.positive_frames));
            fp.push_back(h.false_positives);
            positive = h.positive_frames;
            ++seeds;
          }
          for (size_t k = 0; k < baselines.size(); ++k)
            base[k] = HitRates(r, s, baselines[k], keyframes, false);
        }
        if (seeds == 0) continue;
        std::vector<TableCell> row = {
            TableCell::Text(overall ? "overall" : r.sequences[s].spec.name),
            TableCell::Text(configs[c].name),
            TableCell::Text(keyframes ? "keyframes" : "all"),
            TableCell::Integer(positive),
            MS(hit, 1),
            MS(aligned, 1),
            MS(fixed, 1)};
        for (const auto& b : base) row.push_back(MS(b, 1));
        row.push_back(MS(fp, 1));
        row.push_back(TableCell::Integer(seeds));
        t.trail_success.AddRow(row);
      }
    }
  }

  // Depth sources.
  t.trajectory.title =
      "Depth source: trajectory vs groundtruth.txt (Sim(3) ATE, RPE Δ=1 frame); "
      "keyframe depth vs depth/ (median-scaled, last revision per keyframe)";
  t.trajectory.columns = {
      "sequence",        "config",           "ATE rmse m",       "ATE % of path", "RPE trans m",
      "RPE rot deg",     "tracked %",        "lost frames",      "loss events",   "depth keyframes",
      "depth rel error", "idepth error 1/m", "depth coverage %", "note"};
  // Ground and obstacles.
  t.ground.title = "Ground plane vs ground.txt and obstacle masks vs obstacle_mask/";
  t.ground.columns = {"sequence",          "config",          "ground frames", "normal error deg",
                      "|pitch error| deg", "obstacle frames", "obstacle IoU"};
  t.validator.title = "Validator: `compromised` against wrong hypotheses";
  t.validator.columns = {"sequence", "config",    "frames", "compromised",
                         "wrong",    "precision", "recall"};
  for (int s = 0; s < nseq; ++s) {
    for (int c : contenders) {
      const auto runs = RunsOf(r, s, c);
      std::vector<double> dk, drel, dinv, dcov, ate, frac, rpet, rper, tracked, lost, events,
          gframes, gn, gp, oframes, iou, vframes, comp, wrong, prec, rec;
      std::string note;
      bool tracking = false, ground = false, validation = false;
      for (auto* run : runs) {
        const RunMetrics& m = run->metrics;
        if (m.has_tracking) {
          tracking = true;
          tracked.push_back(100.0 * m.tracking.ok_frames / std::max(1, m.tracking.frames));
          lost.push_back(m.tracking.lost_frames);
          events.push_back(m.tracking.loss_events);
          if (m.depth_keyframes > 0) {
            dk.push_back(m.depth_keyframes);
            drel.push_back(m.depth_relative_error);
            dinv.push_back(m.depth_inverse_error);
            dcov.push_back(100.0 * m.depth_coverage);
          }
          if (m.has_trajectory) {
            ate.push_back(m.ate_rmse_m);
            frac.push_back(100.0 * m.ate_fraction_of_path);
            rpet.push_back(m.rpe_translation_m);
            rper.push_back(m.rpe_rotation_deg);
          } else if (note.empty()) {
            note = m.trajectory_reason;
          }
        }
        if (m.ground_frames > 0 || m.obstacle_frames > 0) {
          ground = true;
          gframes.push_back(m.ground_frames);
          gn.push_back(m.ground_normal_deg);
          gp.push_back(m.ground_abs_pitch_deg);
          oframes.push_back(m.obstacle_frames);
          iou.push_back(m.obstacle_iou);
        }
        if (m.has_validation) {
          validation = true;
          vframes.push_back(m.validator.frames);
          comp.push_back(m.validator.compromised);
          wrong.push_back(m.validator.wrong);
          prec.push_back(m.validator.precision);
          rec.push_back(m.validator.recall);
        }
      }
      const TableCell seq = TableCell::Text(r.sequences[s].spec.name);
      const TableCell cfg = TableCell::Text(configs[c].name);
      if (tracking)
        t.trajectory.AddRow({seq, cfg, MS(ate, 3), MS(frac, 2), MS(rpet, 4), MS(rper, 3),
                             MS(tracked, 1), MS(lost, 1), MS(events, 1), MS(dk, 1), MS(drel, 3),
                             MS(dinv, 4), MS(dcov, 1), TableCell::Text(note)});
      if (ground)
        t.ground.AddRow(
            {seq, cfg, MS(gframes, 1), MS(gn, 2), MS(gp, 2), MS(oframes, 1), MS(iou, 3)});
      if (validation)
        t.validator.AddRow(
            {seq, cfg, MS(vframes, 1), MS(comp, 1), MS(wrong, 1), MS(prec, 3), MS(rec, 3)});
    }
  }

  // Speed (serial pass).
  t.speed.title = "Speed (serial pass, one run per config, no masks written)";
  t.speed.columns = {"config", "sequence", "node", "calls", "mean ms", "p95 ms", "fps"};
  for (const auto& run : r.speed) {
    const TableCell cfg = TableCell::Text(configs[run.config].name);
    const TableCell seq = TableCell::Text(r.sequences[run.sequence].spec.name);
    if (!run.ok) {
      t.speed.AddRow({cfg, seq, TableCell::Text("(run failed)"), TableCell(), TableCell(),
                      TableCell(), TableCell()});
      continue;
    }
    const records::SummaryRecord& sm = run.metrics.summary;
    for (const auto& [node, timing] : sm.nodes)
      t.speed.AddRow({cfg, seq, TableCell::Text(node), TableCell::Integer(timing.calls),
                      TableCell::Number(timing.mean_ms, 2), TableCell::Number(timing.p95_ms, 2),
                      TableCell()});
    t.speed.AddRow({cfg, seq, TableCell::Text("(whole run)"), TableCell::Integer(sm.frames),
                    TableCell::Number(sm.frames > 0 ? 1000.0 * sm.wall_s / sm.frames : NAN, 2),
                    TableCell(),
                    TableCell::Number(sm.wall_s > 0 ? sm.frames / sm.wall_s : NAN, 1)});
  }

  // Closed loop: one row per scenario flown (flights of several world seeds pooled), then overall.
  {
    const auto& flights = r.spec.flights;
    std::vector<int> flown;  // configs that flew something: contenders first, then baselines
    for (const std::vector<int>* group : {&contenders, &baselines})
      for (int c : *group)
        for (const auto& f : r.flights)
          if (f.config == c) {
            flown.push_back(c);
            break;
          }
    std::vector<std::string> scenarios;
    for (const auto& f : flights)
      if (std::find(scenarios.begin(), scenarios.end(), f.scenario) == scenarios.end())
        scenarios.push_back(f.scenario);
    t.closed_loop.title =
        "Closed loop: distance flown, m (mean ± std over the flights) and flights that reached "
        "the end";
    t.closed_loop.columns = {"scenario", "entries"};
    for (int c : flown) {
      const std::string name =
          configs[c].baseline ? BaselineColumn(configs[c].name, "m") : configs[c].name + " m";
      t.closed_loop.columns.push_back(name);
      t.closed_loop.columns.push_back(configs[c].name + " reached");
    }
    auto row_of = [&](const std::string& label, const std::function<bool(const EvalFlight&)>& in) {
      std::vector<TableCell> row = {TableCell::Text(label), TableCell()};
      std::set<int> entries;
      for (size_t i = 0; i < flights.size(); ++i)
        if (in(flights[i])) entries.insert(static_cast<int>(i));
      row[1] = TableCell::Integer(static_cast<int64_t>(entries.size()));
      for (int c : flown) {
        std::vector<double> distance;
        int reached = 0, total = 0;
        for (const auto& f : r.flights) {
          if (f.config != c || !entries.count(f.flight)) continue;
          ++total;
          if (!f.ok) continue;
          distance.push_back(f.record.distance_m);
          reached += f.record.reached_end ? 1 : 0;
        }
        const MeanStd m = ComputeMeanStd(distance);
        row.push_back(m.count == 0   ? TableCell()
                      : m.count == 1 ? TableCell::Number(m.mean, 1)
                                     : TableCell::MeanStd(m.mean, m.std, 1));
        row.push_back(total ? TableCell::Text(std::to_string(reached) + "/" + std::to_string(total))
                            : TableCell());
      }
      t.closed_loop.AddRow(row);
    };
    for (const auto& sc : scenarios)
      row_of(sc, [&](const EvalFlight& f) { return f.scenario == sc; });
    if (scenarios.size() > 1) row_of("overall", [](const EvalFlight&) { return true; });
  }
  t.flights.title = "Flights";
  t.flights.columns = {"flight", "scenario", "world seed", "length m", "config",
                       "seed",   "status",   "distance m", "end",      "mean offset m",
                       "wall s", "folder",   "error"};
  for (const auto& f : r.flights) {
    const EvalFlight& fl = r.spec.flights[f.flight];
    t.flights.AddRow(
        {TableCell::Text(fl.name), TableCell::Text(fl.scenario), TableCell::Integer(fl.seed),
         TableCell::Number(fl.length_m, 1), TableCell::Text(configs[f.config].name),
         TableCell::Integer(f.seed), TableCell::Text(f.ok ? "ok" : "failed"),
         f.ok ? TableCell::Number(f.record.distance_m, 1) : TableCell(),
         f.ok ? TableCell::Text(f.record.end_reason) : TableCell(),
         f.ok ? TableCell::Number(f.record.mean_offset_m, 3) : TableCell(),
         TableCell::Number(f.wall_s, 1), TableCell::Text(f.dir), TableCell::Text(f.error)});
  }

  t.runs.title = "Runs";
  t.runs.columns = {"sequence", "config", "seed", "status", "wall s", "frames", "folder", "error"};
  for (const auto& run : r.runs)
    t.runs.AddRow({TableCell::Text(r.sequences[run.sequence].spec.name),
                   TableCell::Text(configs[run.config].name), TableCell::Integer(run.seed),
                   TableCell::Text(run.ok ? "ok" : "failed"), TableCell::Number(run.wall_s, 1),
                   TableCell::Integer(run.metrics.frames), TableCell::Text(run.dir),
                   TableCell::Text(run.error)});
  return t;
}

std::vector<std::string> WriteReport(const EvaluationResult& r, const std::string& dir) {
  std::vector<std::string> written;
  fs::create_directories(fs::path(dir) / "plots");
  const ReportTables tables = BuildReportTables(r);
  for (const auto& [stem, table] : tables.All()) {
    const std::string p = (fs::path(dir) / (stem + ".csv")).string();
    WriteCsvTableFile(p, *table);
    written.push_back(p);
  }
  {
    const std::string p = (fs::path(dir) / "report.json").string();
    std::ofstream out(p);
    records::JsonWriterOptions jo;
    jo.indent = 2;
    records::JsonWriter w(out, jo);
    w.BeginObject();
    w.Key("eval_file").String(r.spec.file);
    w.Key("seeds").BeginArray();
    for (int s : r.spec.seeds) w.Int(s);
    w.EndArray();
    w.Key("keyframe_mode").String(r.spec.keyframe_mode == KeyframeMode::kRun ? "run" : "every_n");
    w.Key("keyframe_every").Int(r.spec.keyframe_every);
    w.Key("wall_s").Double(r.wall_s);
    w.Key("failed_runs").Int(r.failed_runs());
    w.Key("skipped_sequences").BeginArray();
    for (const auto& s : r.sequences)
      if (!s.available)
        w.BeginObject()
            .Key("name")
            .String(s.spec.name)
            .Key("reason")
            .String(s.skip_reason)
            .EndObject();
    w.EndArray();
    w.Key("tables").BeginObject();
    for (const auto& [stem, table] : tables.All()) {
      w.Key(stem);
      WriteJsonTable(w, *table);
    }
    w.EndObject();
    w.EndObject();
    out << "\n";
    if (!out) throw std::runtime_error("cannot write " + p);
    written.push_back(p);
  }

  // Plots.
  std::vector<std::pair<std::string, std::string>> plots;  // file, caption
  auto save = [&](const std::string& name, const cv::Mat& image, const std::string& caption) {
    if (image.empty()) return;
    const std::string p = (fs::path(dir) / "plots" / name).string();
    WritePng(p, image);
    written.push_back(p);
    plots.push_back({"plots/" + name, caption});
  };
  for (bool keyframes : {true, false}) {
    // One bar per contender, then the baselines in greys: the fixed region and `baselines:`.
    BarChartData d;
    d.title = std::string("Trail success, ") + (keyframes ? "keyframes" : "every frame") +
              (r.spec.seeds.size() == 1 ? " (one seed; grey: baselines)"
                                        : " (mean +- std over seeds; grey: baselines)");
    d.y_label = "hit %";
    std::vector<int> shown;
    for (size_t s = 0; s < r.sequences.size(); ++s)
      if (r.sequences[s].available && r.sequences[s].has_trail_gt) {
        d.groups.push_back(r.sequences[s].spec.name);
        shown.push_back(static_cast<int>(s));
      }
    auto add_series = [&](const std::string& name, const cv::Scalar& colour,
                          const std::function<std::vector<double>(int)>& rates) {
      std::vector<double> v, e;
      for (int s : shown) {
        const MeanStd m = ComputeMeanStd(rates(s));
        v.push_back(m.count ? m.mean : NAN);
        e.push_back(m.count > 1 ? m.std : (m.count ? 0.0 : NAN));
      }
      d.series.push_back(name);
      d.colors.push_back(colour);
      d.values.push_back(v);
      d.errors.push_back(e);
    };
    const std::vector<int> contenders = Contenders(r.spec), baselines = BaselineConfigs(r.spec);
    for (size_t k = 0; k < contenders.size(); ++k)
      add_series(r.spec.configs[contenders[k]].name, PaletteColor(static_cast<int>(k)),
                 [&](int s) { return HitRates(r, s, contenders[k], keyframes, false); });
    // Greys from dark to light, one a baseline.
    auto grey = [&](size_t k) {
      const double g = 80 + 110.0 * k / std::max<size_t>(1, baselines.size());
      return cv::Scalar(g, g, g);
    };
    add_series(std::string("baseline: ") + kFixedRegion, grey(0),
               [&](int s) { return FixedRegionHitRates(r, s, keyframes); });
    for (size_t k = 0; k < baselines.size(); ++k)
      add_series("baseline: " + r.spec.configs[baselines[k]].name, grey(k + 1),
                 [&](int s) { return HitRates(r, s, baselines[k], keyframes, false); });
    if (d.groups.empty()) continue;
    BarChartOptions bo;
    bo.y_max = 110;
    bo.value_decimals = 0;
    bo.style.size = cv::Size(std::max(960, (20 * static_cast<int>(d.series.size()) + 60) *
                                                   static_cast<int>(d.groups.size()) +
                                               200),
                             540);
    save(keyframes ? "trail_success_keyframes.png" : "trail_success_all.png", RenderBarChart(d, bo),
         d.title);
  }
  for (size_t s = 0; s < r.sequences.size(); ++s) {
    std::vector<TrajectorySeries> series;
    for (size_t c = 0; c < r.spec.configs.size(); ++c) {
      if (r.spec.configs[c].baseline) continue;
      for (auto* run : RunsOf(r, static_cast<int>(s), static_cast<int>(c))) {
        if (!run->metrics.has_trajectory) continue;
        if (series.empty())
          series.push_back({"ground truth", run->metrics.ground_truth, cv::Scalar(0, 0, 0)});
        series.push_back({r.spec.configs[c].name + " (seed " + std::to_string(run->seed) + ")",
                          run->metrics.aligned_estimate, PaletteColor(static_cast<int>(c))});
        break;
      }
    }
    if (series.empty()) continue;
    TrajectoryPlotOptions to;
    to.title = "Trajectory, " + r.sequences[s].spec.name + " (top view, Sim(3)-aligned)";
    to.horizontal_axis = 0;  // trailsim world: x along the trail, y left, z up
    to.vertical_axis = 1;
    save("trajectory_" + r.sequences[s].spec.name + ".png", RenderTrajectoryPlot(series, to),
         to.title);
  }
  {
    std::vector<NodeTimingBar> bars;
    for (const auto& run : r.speed) {
      if (!run.ok) continue;
      for (const auto& [node, timing] : run.metrics.summary.nodes) {
        const std::string name = r.spec.configs[run.config].name + ": " + node;
        bars.push_back({name, timing.mean_ms, timing.p95_ms});
        // --profile's stages under their node (mean per stage call, no p95).
        for (const auto& [stage, st] : timing.stages)
          bars.push_back({name + " / " + stage, st.mean_ms, std::nan("")});
      }
    }
    if (!bars.empty()) {
      TimingPlotOptions po;
      po.title = "Time per node (serial pass)";
      int label = 0;
      for (const auto& b : bars) label = std::max(label, PlotCanvas::TextWidth(b.node, 0.55));
      po.style.margin_left = label + 20;
      po.style.size =
          cv::Size(960 + label, std::max(360, 60 + 26 * static_cast<int>(bars.size()) + 90));
      save("node_times.png", RenderTimingPlot(bars, po), po.title);
    }
  }
  save("examples.png", ExampleStrip(r),
       "Example frames per config: two hits and two misses (yellow ground truth, green hit, red "
       "miss)");

  // report.md
  const std::string p = (fs::path(dir) / "report.md").string();
  std::ofstream md(p);
  md << "# trailscope evaluation\n\n";
  md << "- eval file: `" << r.spec.file << "`\n";
  md << "- seeds: ";
  for (size_t i = 0; i < r.spec.seeds.size(); ++i) md << (i ? ", " : "") << r.spec.seeds[i];
  md << "\n- keyframes: "
     << (r.spec.keyframe_mode == KeyframeMode::kRun
             ? std::string("the frames each run marked as keyframes")
             : "every " + std::to_string(r.spec.keyframe_every) +
                   "th frame (the same for every config)")
     << "\n";
  int failed_flights = 0;
  for (const auto& f : r.flights) failed_flights += f.ok ? 0 : 1;
  if (!r.flights.empty())
    md << "- flights: " << r.flights.size() << " (" << failed_flights << " failed)\n";
  md << "- runs: " << r.runs.size() << " (" << r.failed_runs() - failed_flights
     << " failed), wall time " << static_cast<int>(std::lround(r.wall_s)) << " s\n";
  md << "- overall rows pool the sequences each config ran on (sum of hits / sum of positive "
        "frames, "
        "per seed)\n";
  md << "- trail success: conventions.md rule (hit: ≥ 70% of the hypothesis inside the trail "
        "dilated by 2% of the width)";
  if (r.spec.first_scored_frame > 0) md << ", frames from " << r.spec.first_scored_frame << " on";
  md << "\n- baselines (references to beat, not contenders): " << kFixedRegion
     << " = the fixed bottom-centre ellipse of conventions.md";
  for (int b : BaselineConfigs(r.spec))
    md << "; " << r.spec.configs[b].name << " = `" << r.spec.configs[b].path << "`";
  md << "\n";
  for (const auto& s : r.sequences)
    if (!s.available) md << "- skipped sequence `" << s.spec.name << "`: " << s.skip_reason << "\n";
  if (!r.spec.sequences.empty()) {
    md << "\n## Table 2: trail success on keyframes\n\n";
    WriteMarkdownTable(md, tables.table2);
  }
  if (!r.spec.flights.empty()) {
    md << "\n## Closed loop: distance flown\n\n";
    md << "`trailscope fly` of every config on each `flights:` entry (100 m = the whole trail of a "
          "100 m world; reached = end_of_world; one row a flight in `flights.csv`).\n\n";
    WriteMarkdownTable(md, tables.closed_loop);
  }
  const std::vector<std::pair<std::string, const Table*>> sections = {
      {"Trail success", &tables.trail_success},
      {"Depth sources", &tables.trajectory},
      {"Ground and obstacles", &tables.ground},
      {"Validator", &tables.validator},
      {"Speed", &tables.speed}};
  for (const auto& [name, table] : sections) {
    md << "\n## " << name << "\n\n";
    if (table->rows.empty())
      md << "No config in this evaluation produces these metrics.\n";
    else
      WriteMarkdownTable(md, *table);
  }
  md << "\n## Plots\n\n";
  for (const auto& [file, caption] : plots) md << "![" << caption << "](" << file << ")\n\n";
  md << "## Runs\n\nEvery run's outputs and log are in `runs/<sequence>/<config>/seed_<n>/`; "
        "the speed pass in `speed/<config>/`. CSV and JSON: `<table>.csv`, `report.json`.\n";
  if (r.failed_runs() > 0) {
    md << "\nFailed runs:\n\n";
    for (const auto* list : {&r.runs, &r.speed})
      for (const auto& run : *list)
        if (!run.ok)
          md << "- " << r.sequences[run.sequence].spec.name << " / "
             << r.spec.configs[run.config].name << " / seed " << run.seed << ": " << run.error
             << "\n";
    for (const auto& f : r.flights)
      if (!f.ok)
        md << "- flight " << r.spec.flights[f.flight].name << " / " << r.spec.configs[f.config].name
           << " / seed " << f.seed << ": " << f.error << "\n";
  }
  if (!md) throw std::runtime_error("cannot write " + p);
  written.push_back(p);
  return written;
}

}  // namespace trailscope::eval
