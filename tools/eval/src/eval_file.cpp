// Eval file reading and validation (eval_file.h).
#include "trailscope/eval/eval_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <set>
#include <sstream>

#include "trailscope/trailsim/scenario_params.h"

namespace trailscope::eval {
namespace {

namespace fs = std::filesystem;

class Checker {
 public:
  Checker(std::string file, std::vector<std::string>* errors)
      : file_(std::move(file)), errors_(errors) {}

  void Error(const YAML::Node& node, const std::string& message) {
    const YAML::Mark m = node.Mark();
    std::ostringstream s;
    s << file_ << ":" << (m.line >= 0 ? m.line + 1 : 1) << ":" << (m.column >= 0 ? m.column + 1 : 1)
      << ": error: " << message;
    errors_->push_back(s.str());
  }
  // Reports every key of `map` that is not in `allowed`.
  void Keys(const YAML::Node& map, const std::vector<std::string>& allowed,
            const std::string& where) {
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        Error(kv.first, "unknown key '" + key + "' in " + where + " (allowed: " + list + ")");
      }
    }
  }
  bool String(const YAML::Node& n, const std::string& what, std::string* out) {
    if (!n.IsScalar()) {
      Error(n, "'" + what + "' must be a string");
      return false;
    }
    *out = n.Scalar();
    return true;
  }
  bool Int(const YAML::Node& n, const std::string& what, int lo, int hi, int* out) {
    if (n.IsScalar()) {
      try {
        size_t used = 0;
        const long v = std::stol(n.Scalar(), &used);
        if (used == n.Scalar().size() && v >= lo && v <= hi) {
          *out = static_cast<int>(v);
          return true;
        }
      } catch (const std::exception&) {
      }
    }
    Error(n, "'" + what + "' must be an integer in [" + std::to_string(lo) + ", " +
                 std::to_string(hi) + "]");
    return false;
  }
  bool Bool(const YAML::Node& n, const std::string& what, bool* out) {
    if (n.IsScalar() && (n.Scalar() == "true" || n.Scalar() == "false")) {
      *out = n.Scalar() == "true";
      return true;
    }
    Error(n, "'" + what + "' must be true or false");
    return false;
  }
  bool StringList(const YAML::Node& n, const std::string& what, std::vector<std::string>* out) {
    if (!n.IsSequence()) {
      Error(n, "'" + what + "' must be a list of strings");
      return false;
    }
    for (const auto& e : n) {
      std::string s;
      if (String(e, what + " entry", &s)) out->push_back(s);
    }
    return true;
  }

 private:
  std::string file_;
  std::vector<std::string>* errors_;
};

std::string Resolve(const fs::path& base, const std::string& p) {
  fs::path q(p);
  if (q.is_relative()) q = base / q;
  q = q.lexically_normal();
  // "dir/." normalises to "dir/": drop the trailing separator so filename() is the folder's name.
  if (q.filename().empty() && q.has_parent_path() && q != q.root_path()) q = q.parent_path();
  return q.string();
}

bool ParseSize(const std::string& text, int* w, int* h) {
  const size_t x = text.find('x');
  if (x == std::string::npos) return false;
  try {
    size_t a = 0, b = 0;
    *w = std::stoi(text.substr(0, x), &a);
    *h = std::stoi(text.substr(x + 1), &b);
    return a == x && b == text.size() - x - 1 && *w >= 16 && *h >= 16 && *w <= 4096 && *h <= 4096;
  } catch (const std::exception&) {
    return false;
  }
}

bool SafeName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return false;
  return s != "." && s != "..";
}

}  // namespace

bool LoadEvalFile(const std::string& path, EvalSpec* spec, std::vector<std::string>* errors) {
  const size_t errors_before = errors->size();
  *spec = EvalSpec{};
  spec->file = fs::absolute(path).lexically_normal().string();
  const fs::path base = fs::path(spec->file).parent_path();
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    errors->push_back(path + ": error: cannot read the eval file");
    return false;
  } catch (const YAML::ParserException& e) {
    errors->push_back(path + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": error: " + e.msg);
    return false;
  }
  Checker c(path, errors);
  if (!root.IsMap()) {
    c.Error(root, "an eval file is a map with trailscope_eval, sequences, configs, seeds");
    return false;
  }
  c.Keys(
      root,
      {"trailscope_eval", "sequences", "flights", "configs", "baselines", "seeds", "keyframe_mode",
       "keyframe_every", "first_scored_frame", "cache", "plugin_paths", "slurm"},
      "the eval file");
  int version = 0;
  if (!root["trailscope_eval"]) {
    c.Error(root, "missing 'trailscope_eval: 1' (schema version)");
  } else if (c.Int(root["trailscope_eval"], "trailscope_eval", 1, 1000, &version) && version != 1) {
    c.Error(root["trailscope_eval"],
            "unsupported schema version " + std::to_string(version) + " (this trailscope reads 1)");
  }

  // Configs (and baselines) first: sequences refer to configs by name.
  std::set<std::string> config_names;
  auto read_configs = [&](const YAML::Node& list, const std::string& key, bool baseline) {
    const std::string what = baseline ? "a baseline" : "a config";
    for (const auto& n : list) {
      if (!n.IsMap()) {
        c.Error(n, what + " is a map with name, path and optional set");
        continue;
      }
      c.Keys(n, {"name", "path", "set"}, what);
      EvalConfig cfg;
      cfg.baseline = baseline;
      cfg.line = n.Mark().line + 1;
      if (!n["name"])
        c.Error(n, what.substr(2) + " without 'name'");
      else if (c.String(n["name"], "name", &cfg.name) && !SafeName(cfg.name))
        c.Error(n["name"], key + " name '" + cfg.name + "' must be letters, digits, _ - .");
      else if (!config_names.insert(cfg.name).second)
        c.Error(n["name"], "duplicate " + key + " name '" + cfg.name + "'" +
                               (baseline ? " (configs and baselines need different names)" : ""));
      std::string p;
      if (!n["path"]) {
        c.Error(n, what.substr(2) + " without 'path' (a graph file)");
      } else if (c.String(n["path"], "path", &p)) {
        cfg.path = Resolve(base, p);
        if (!fs::is_regular_file(cfg.path))
          c.Error(n["path"], key + " file not found: " + cfg.path);
      }
      if (n["set"]) {
        if (!n["set"].IsMap()) {
          c.Error(n["set"], "'set' must be a map of NODE.PARAM: VALUE");
        } else {
          for (const auto& kv : n["set"]) {
            const std::string k = kv.first.Scalar();
            if (k.find('.') == std::string::npos || k.front() == '.' || k.back() == '.')
              c.Error(kv.first, "'set' key '" + k + "' must be NODE.PARAM");
            else if (!kv.second.IsScalar())
              c.Error(kv.second, "'set' value of '" + k + "' must be a scalar");
            else
              cfg.set.push_back(k + "=" + kv.second.Scalar());
          }
        }
      }
      spec->configs.push_back(cfg);
    }
  };
  const YAML::Node configs = root["configs"];
  if (!configs || !configs.IsSequence() || configs.size() == 0)
    c.Error(configs ? configs : root, "'configs' must be a non-empty list");
  else
    read_configs(configs, "config", false);
  const YAML::Node baselines = root["baselines"];
  if (baselines) {
    if (!baselines.IsSequence())
      c.Error(baselines, "'baselines' must be a list of configs (name, path, optional set)");
    else
      read_configs(baselines, "baseline", true);
  }
  std::set<std::string> baseline_names;
  for (const auto& cfg : spec->configs)
    if (cfg.baseline) baseline_names.insert(cfg.name);

  const std::vector<std::string> scenarios = trailsim::scenario_names();
  std::set<std::string> sequence_names;
  const YAML::Node sequences = root["sequences"];
  const YAML::Node flights = root["flights"];
  if (!sequences && flights) {
    // An evaluation of flights only.
  } else if (!sequences || !sequences.IsSequence() || sequences.size() == 0) {
    c.Error(sequences ? sequences : root,
            "'sequences' must be a non-empty list (or left out when 'flights' is given)");
  } else {
    for (const auto& n : sequences) {
      if (!n.IsMap()) {
        c.Error(n, "a sequence is a map (scenario, path or photo)");
        continue;
      }
      c.Keys(n,
             {"name", "scenario", "seed", "frames", "size", "path", "photo", "mask", "optional",
              "configs"},
             "a sequence");
      EvalSequence s;
      s.line = n.Mark().line + 1;
      const int kinds = (n["scenario"] ? 1 : 0) + (n["path"] ? 1 : 0) + (n["photo"] ? 1 : 0);
      if (kinds != 1) {
        c.Error(n, "a sequence needs exactly one of 'scenario', 'path', 'photo'");
        continue;
      }
      if (n["scenario"]) {
        s.kind = EvalSequence::Kind::kRender;
        if (c.String(n["scenario"], "scenario", &s.scenario) &&
            std::find(scenarios.begin(), scenarios.end(), s.scenario) == scenarios.end()) {
          std::string list;
          for (const auto& a : scenarios) list += (list.empty() ? "" : ", ") + a;
          c.Error(n["scenario"],
                  "unknown trailsim scenario '" + s.scenario + "' (known: " + list + ")");
        }
      } else if (n["path"]) {
        s.kind = EvalSequence::Kind::kFolder;
        std::string p;
        if (c.String(n["path"], "path", &p)) s.path = Resolve(base, p);
      } else {
        s.kind = EvalSequence::Kind::kPhoto;
        std::string p;
        if (c.String(n["photo"], "photo", &p)) s.photo = Resolve(base, p);
        if (!n["mask"])
          c.Error(n, "a photo sequence needs 'mask' (its trail mask)");
        else if (c.String(n["mask"], "mask", &p))
          s.mask = Resolve(base, p);
      }
      if (n["mask"] && s.kind != EvalSequence::Kind::kPhoto)
        c.Error(n["mask"], "'mask' belongs to photo sequences");
      if (n["seed"]) c.Int(n["seed"], "seed", 0, 2000000000, &s.seed);
      if (n["frames"]) c.Int(n["frames"], "frames", 2, 1000000, &s.frames);
      if (n["size"]) {
        std::string text;
        if (c.String(n["size"], "size", &text) && !ParseSize(text, &s.width, &s.height))
          c.Error(n["size"], "'size' must be WxH, e.g. 640x480");
      }
      if (s.kind == EvalSequence::Kind::kFolder && (n["seed"] || n["frames"] || n["size"]))
        c.Error(n, "'seed', 'frames' and 'size' do not apply to a folder sequence");
      if (n["optional"]) c.Bool(n["optional"], "optional", &s.optional);
      if (n["configs"]) {
        c.StringList(n["configs"], "configs", &s.configs);
        for (size_t i = 0; i < s.configs.size(); ++i)
          if (baseline_names.count(s.configs[i]))
            c.Error(n["configs"][i], "'" + s.configs[i] +
                                         "' is a baseline: baselines run on every sequence with "
                                         "trail ground truth");
          else if (!config_names.count(s.configs[i]))
            c.Error(n["configs"][i], "unknown config '" + s.configs[i] + "'");
      }
      // Default name: the scenario, or the folder / photo file name.
      if (n["name"]) {
        c.String(n["name"], "name", &s.name);
      } else {
        s.name = s.kind == EvalSequence::Kind::kRender   ? s.scenario
                 : s.kind == EvalSequence::Kind::kFolder ? fs::path(s.path).filename().string()
                                                         : fs::path(s.photo).stem().string();
      }
      if (!SafeName(s.name))
        c.Error(n["name"] ? n["name"] : n,
                "sequence name '" + s.name + "' must be letters, digits, _ - .");
      else if (!sequence_names.insert(s.name).second)
        c.Error(n["name"] ? n["name"] : n, "duplicate sequence name '" + s.name + "'");
      // A missing input is an error unless the sequence is optional (then skipped at run time).
      if (!s.optional) {
        if (s.kind == EvalSequence::Kind::kFolder && !s.path.empty() && !fs::is_directory(s.path))
          c.Error(n["path"], "sequence folder not found: " + s.path);
        if (s.kind == EvalSequence::Kind::kPhoto && !s.photo.empty() &&
            !fs::is_regular_file(s.photo))
          c.Error(n["photo"], "photo not found: " + s.photo);
        if (s.kind == EvalSequence::Kind::kPhoto && !s.mask.empty() && !fs::is_regular_file(s.mask))
          c.Error(n["mask"], "mask not found: " + s.mask);
      }
      spec->sequences.push_back(s);
    }
  }

  if (flights) {
    std::set<std::string> flight_names;
    if (!flights.IsSequence() || flights.size() == 0) {
      c.Error(flights,
              "'flights' must be a non-empty list of '- fly: { scenario, seed, length_m }'");
    } else {
      for (const auto& n : flights) {
        if (!n.IsMap() || !n["fly"] || !n["fly"].IsMap()) {
          c.Error(n,
                  "a flight is a map with 'fly: { scenario, seed, length_m }' (and optional "
                  "name, configs)");
          continue;
        }
        c.Keys(n, {"fly", "name", "configs"}, "a flight");
        const YAML::Node f = n["fly"];
        c.Keys(f, {"scenario", "seed", "length_m", "size"}, "fly:");
        EvalFlight fl;
        fl.line = n.Mark().line + 1;
        if (!f["scenario"] || !f["seed"] || !f["length_m"])
          c.Error(f, "'fly:' needs scenario, seed and length_m");
        if (f["scenario"] && c.String(f["scenario"], "scenario", &fl.scenario) &&
            std::find(scenarios.begin(), scenarios.end(), fl.scenario) == scenarios.end()) {
          std::string list;
          for (const auto& a : scenarios) list += (list.empty() ? "" : ", ") + a;
          c.Error(f["scenario"],
                  "unknown trailsim scenario '" + fl.scenario + "' (known: " + list + ")");
        }
        if (f["seed"]) c.Int(f["seed"], "seed", 0, 2000000000, &fl.seed);
        if (f["length_m"]) {
          bool ok = f["length_m"].IsScalar();
          if (ok) {
            try {
              size_t used = 0;
              fl.length_m = std::stod(f["length_m"].Scalar(), &used);
              ok = used == f["length_m"].Scalar().size() && fl.length_m >= 1 &&
                   fl.length_m <= 100000;
            } catch (const std::exception&) {
              ok = false;
            }
          }
          if (!ok) c.Error(f["length_m"], "'length_m' must be a number of metres in [1, 100000]");
        }
        if (f["size"]) {
          std::string text;
          if (c.String(f["size"], "size", &text) && !ParseSize(text, &fl.width, &fl.height))
            c.Error(f["size"], "'size' must be WxH, e.g. 320x240");
        }
        if (n["configs"]) {
          c.StringList(n["configs"], "configs", &fl.configs);
          for (size_t i = 0; i < fl.configs.size(); ++i)
            if (!config_names.count(fl.configs[i]))
              c.Error(n["configs"][i], "unknown config '" + fl.configs[i] + "'");
        }
        if (n["name"])
          c.String(n["name"], "name", &fl.name);
        else
          fl.name = fl.scenario + "-" + std::to_string(fl.seed);
        if (!SafeName(fl.name))
          c.Error(n["name"] ? n["name"] : n,
                  "flight name '" + fl.name + "' must be letters, digits, _ - .");
        else if (!flight_names.insert(fl.name).second)
          c.Error(n["name"] ? n["name"] : n,
                  "duplicate flight name '" + fl.name + "' (give the flights names)");
        spec->flights.push_back(fl);
      }
    }
  }

  const YAML::Node seeds = root["seeds"];
  if (!seeds) {
    spec->seeds = {7};
  } else if (!seeds.IsSequence() || seeds.size() == 0) {
    c.Error(seeds, "'seeds' must be a non-empty list of integers");
  } else {
    for (const auto& s : seeds) {
      int v = 0;
      if (c.Int(s, "seed", 0, 2000000000, &v)) {
        if (std::find(spec->seeds.begin(), spec->seeds.end(), v) != spec->seeds.end())
          c.Error(s, "duplicate seed " + std::to_string(v));
        else
          spec->seeds.push_back(v);
      }
    }
  }
  if (root["keyframe_mode"]) {
    std::string m;
    if (c.String(root["keyframe_mode"], "keyframe_mode", &m)) {
      if (m == "every_n")
        spec->keyframe_mode = KeyframeMode::kEveryN;
      else if (m == "run")
        spec->keyframe_mode = KeyframeMode::kRun;
      else
        c.Error(root["keyframe_mode"], "'keyframe_mode' must be every_n or run");
    }
  }
  if (root["keyframe_every"])
    c.Int(root["keyframe_every"], "keyframe_every", 1, 100000, &spec->keyframe_every);
  if (root["first_scored_frame"])
    c.Int(root["first_scored_frame"], "first_scored_frame", 0, 100000000,
          &spec->first_scored_frame);
  if (root["cache"]) {
    std::string p;
    if (c.String(root["cache"], "cache", &p)) spec->cache = Resolve(base, p);
  }
  if (root["plugin_paths"]) {
    std::vector<std::string> dirs;
    if (c.StringList(root["plugin_paths"], "plugin_paths", &dirs))
      for (size_t i = 0; i < dirs.size(); ++i) {
        spec->plugin_paths.push_back(Resolve(base, dirs[i]));
        // A missing folder is an error here, not a plugin "not found" in every run's log.
        if (!fs::is_directory(spec->plugin_paths.back()))
          c.Error(root["plugin_paths"][i], "plugin folder not found: " + spec->plugin_paths.back());
      }
  }
  if (root["slurm"]) {
    const YAML::Node n = root["slurm"];
    if (!n.IsMap()) {
      c.Error(n,
              "'slurm' must be a map of sbatch options (partition, account, time, "
              "cpus_per_task, mem, max_running)");
    } else {
      c.Keys(n, {"partition", "account", "time", "cpus_per_task", "mem", "max_running"},
             "the slurm map");
      SlurmOptions& o = spec->slurm;
      auto text = [&](const char* key, std::string* out,
                      std::string (*check)(const std::string&, const std::string&)) {
        if (!n[key] || !c.String(n[key], std::string("slurm.") + key, out)) return;
        const std::string problem = check(*out, std::string("'slurm.") + key + "'");
        if (!problem.empty()) c.Error(n[key], problem);
      };
      text("partition", &o.partition, CheckSlurmName);
      text("account", &o.account, CheckSlurmName);
      text("time", &o.time, CheckSlurmTime);
      text("mem", &o.mem, CheckSlurmMem);
      if (n["cpus_per_task"])
        c.Int(n["cpus_per_task"], "slurm.cpus_per_task", 1, 4096, &o.cpus_per_task);
      if (n["max_running"])
        c.Int(n["max_running"], "slurm.max_running", 1, 1000000, &o.max_running);
    }
  }
  return errors->size() == errors_before;
}

}  // namespace trailscope::eval
