// The trailscope command line: run, validate, plugins, inspect (conventions.md, "Graph files").
#include <trailscope/camera.h>
#include <trailscope/eval/eval_command.h>  // `trailscope eval` (tools/eval, linked by cli/)
#include <trailscope/host/crash_report.h>
#include <trailscope/host/flight_graph.h>
#include <trailscope/host/graph.h>
#include <trailscope/host/graph_edit.h>
#include <trailscope/host/log.h>
#include <trailscope/host/registry.h>
#include <trailscope/host/runner.h>
#include <trailscope/host/stop_signals.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/core/utils/logger.hpp>
#include <optional>
#include <string>
#include <vector>

#ifdef TRAILSCOPE_HAS_ROS
#include <trailscope/ros/bag_sequence.h>  // the bag reader (ros/, linked by cli/)
#endif

namespace fs = std::filesystem;
using namespace trailscope;
using namespace trailscope::host;

namespace {

constexpr int kExitOk = 0, kExitFailure = 1, kExitUsage = 2;

const char* kMainHelp =
    R"(trailscope: find and track a forest trail in monocular drone video, aided by 3-D from SLAM.

usage: trailscope <command> [options]

commands:
  run CONFIG        run a graph file on an input sequence and write the run outputs
  validate CONFIG   check a graph file (every problem at once, with file:line:column) without running it
  plugins           list the plugins found in the search paths
  inspect PLUGIN    print a plugin's node classes: ports, sync policies and parameters
  fly CONFIG        closed loop: the drone flies a trailsim trail on the config's own output
  eval EVAL.yaml    evaluation over sequences, configs and seeds: report.md, CSV, JSON, plots

Run 'trailscope <command> --help' for a command's options.
)";

const char* kRunHelp = R"(usage: trailscope run CONFIG [options]

Runs the graph in CONFIG (YAML, schema 1) and writes its outputs into the output folder:
frames.jsonl, trajectory.txt, keyframes.jsonl, overlay.mp4, summary.json (and masks/, keyframes/).

options:
  --input P          input video, sequence folder or ROS bag; sets ${input} and the source's path
  --camera F         camera file (OpenCV or ROS camera_info YAML); wins over the graph's camera:
  --output D         output folder; sets ${output} (default: out/<config name>)
  --seed N           graph seed (overrides the file's seed:)
  --set NODE.PARAM=VALUE   override a node parameter (repeatable), for ablations
  --plugin-path D    search D for plugins first (repeatable)
  --save-masks       write masks/<seq>_trail.png and masks/<seq>_obstacles.png for every frame
  --save-keyframes   write keyframes/<id>_<rev>_idepth.tiff, _var.tiff and _cloud.ply
  --bag FILE         also write the results into a ROS bag (the sink_rosbag plugin, built with ROS)
  --realtime         pace the input like a camera; slow nodes on their own threads; drops counted
  --profile          add each node's internal stages (calls, mean and total ms) to summary.json
  --check-packets    hold every emitted packet against its role's invariants (docs/roles.md); the
                     first broken one fails the run, naming node, packet and invariant (also on with
                     TRAILSCOPE_CHECK_PACKETS=1, which ctest sets for every test)
  --threads N        library threads for the nodes' parallel loops (default 1 in replay, the
                     machine's cores with --realtime); replay outputs are the same for every N
  --quiet            no progress line, warnings and errors only
  --verbose          debug messages (plugin search paths tried, ...)
  -h, --help         this help

exit status: 0 when every output is complete, 1 when the run failed (a node's error, a failed write, a
node past its timeout_ms), 2 for bad usage or an invalid graph, 130 / 143 when stopped by SIGINT / SIGTERM
(after the current frame, outputs finished), 128+N when a plugin crashed with signal N (node and frame
named). Every exit but 2 leaves summary.json, with ok: false and the error when the run did not succeed.
)";

const char* kFlyHelp =
    R"(usage: trailscope fly CONFIG --scenario S --seed N --length METRES --output D [options]

Closed loop (issue 21): the config runs with its source replaced by source_trailsim_live, which flies
a simulated drone through trailsim world S (seed N, a trail of METRES after the start) on the
commands of an added controller_trail node, which steers on the config's trail estimate, ground
plane and validation (a config without a detector flies straight ahead: the baseline). Simulated
time advances one frame period (1/25 s) per frame, whatever the pipeline costs. The flight stops
when the drone leaves the trail (the terrain point below the camera farther than half the local
trail width + 0.5 m from the main trail's centre line for more than 1 s; a fork's branch is off
the trail), comes within 0.3 m of an object, reaches the end, or runs past the time limit.

Outputs: those of `run` (frames.jsonl, overlay.mp4 of the flight, summary.json, ...), plus
flight.json (distance_m along the centre line, end_reason left_trail | collision | end_of_world |
timeout, time_s, mean_offset_m, ...), flight.jsonl (the ground truth of every frame),
flight_graph.yaml (the graph that ran) and camera.yaml.

options:
  --scenario S       trailsim scenario (straight, curved, fork, distractors, slope, dark, wander, litter)
  --seed N           world seed
  --length METRES    trail length to fly, after the start (e.g. 100)
  --output D         output folder
  --size WxH         image size, default 320x240
  --seed-graph N     graph seed (default: the config's seed:)
  --set NODE.PARAM=VALUE   override a node parameter; the source is the config's source id
                     (e.g. video.time_limit_s=30), the controller 'control'
  --plugin-path D    search D for plugins first (repeatable)
  --realtime         simulated realtime: each frame's command reaches the drone after the
                     pipeline's measured time on that frame (the sum of its nodes' times: no
                     concurrency), and the camera frames in between are skipped, as a camera
                     would drop them; flight.json adds skipped and mean_latency_ms
  --quiet, --verbose as for run

exit status: 0 when the flight ended in any of the four ways, 1 when it failed, 2 for bad usage.
)";

const char* kValidateHelp =
    R"(usage: trailscope validate CONFIG [--input P] [--camera F] [--output D] [--set NODE.PARAM=VALUE]... [--plugin-path D]...

Reads the whole graph file and reports every problem at once, each as file:line:column: unknown keys, wrong
types, values out of range, unknown plugins or ports, type mismatches, cycles, required inputs left open.
Nothing is run. Exit status 0 when the graph is valid, 2 otherwise.
)";

const char* kPluginsHelp = R"(usage: trailscope plugins [--plugin-path D]... [--verbose]

Lists the built-in node classes and every plugin found in the search paths, in order: --plugin-path,
$TRAILSCOPE_PLUGIN_PATH, the build tree (only for a trailscope run from its build tree),
<prefix>/lib/trailscope/plugins. Refused plugins are listed with why and what to change; the exit status is
1 when any plugin is refused, 0 otherwise.
)";

const char* kInspectHelp = R"(usage: trailscope inspect PLUGIN [--plugin-path D]...

Prints what PLUGIN offers: version, file, fingerprint, and for each node class its input ports (type, sync
policy, required), output ports and parameters (type, default, range, documentation).
)";

struct Args {
  std::string command, target;
  // fly
  std::string scenario;
  std::optional<uint64_t> world_seed, graph_seed;
  double length_m = 0;
  int width = 320, height = 240;
  std::string bag;  // --bag: a sink_rosbag beside the graph's sink_run
  GraphOverrides ov;
  bool realtime = false, quiet = false, verbose = false, help = false;
  int threads = 0;  // 0: the default (RunOptions::threads)
  bool profile = false;
  bool check_packets = false;
  std::string error;
};

Args parse(int argc, char** argv) {
  Args a;
  if (argc < 2) return a;
  a.command = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= argc) {
        a.error = std::string(flag) + " needs a value";
        return {};
      }
      return argv[++i];
    };
    if (s == "-h" || s == "--help")
      a.help = true;
    else if (s == "--input")
      a.ov.input = value("--input");
    else if (s == "--camera")
      a.ov.camera = value("--camera");
    else if (s == "--output")
      a.ov.output = value("--output");
    else if (s == "--seed" || s == "--seed-graph") {
      const std::string v = value(s.c_str());
      char* end = nullptr;
      const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
      if (v.empty() || *end || v[0] == '-')
        a.error = s + " needs a non-negative integer, got '" + v + "'";
      else if (s == "--seed-graph")
        a.graph_seed = n;
      else if (a.command == "fly")
        a.world_seed = n;  // fly: --seed is the world's; the graph's is --seed-graph
      else
        a.ov.seed = n;
    } else if (a.command == "fly" && s == "--scenario")
      a.scenario = value("--scenario");
    else if (a.command == "fly" && s == "--length") {
      const std::string v = value("--length");
      char* end = nullptr;
      a.length_m = std::strtod(v.c_str(), &end);
      if (v.empty() || *end || !(a.length_m > 0 && a.length_m <= 1e5))
        a.error = "--length needs a number of metres in (0, 100000], got '" + v + "'";
    } else if (a.command == "fly" && s == "--size") {
      const std::string v = value("--size");
      if (std::sscanf(v.c_str(), "%dx%d", &a.width, &a.height) != 2 || a.width < 16 ||
          a.height < 16 || a.width > 8192 || a.height > 8192)
        a.error = "--size needs WxH (16..8192 each), got '" + v + "'";
    } else if (s == "--set")
      a.ov.sets.push_back(value("--set"));
    else if (s == "--plugin-path")
      a.ov.plugin_paths.push_back(value("--plugin-path"));
    else if (s == "--save-masks")
      a.ov.sink_flags["save_masks"] = "true";
    else if (s == "--save-keyframes")
      a.ov.sink_flags["save_keyframes"] = "true";
    else if (s == "--bag")
      a.bag = value("--bag");
    else if (s == "--realtime")
      a.realtime = true;
    else if (s == "--profile")
      a.profile = true;
    else if (s == "--check-packets")
      a.check_packets = true;
    else if (s == "--threads") {
      const std::string v = value("--threads");
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end || n < 1 || n > 256)
        a.error = "--threads needs an integer from 1 to 256, got '" + v + "'";
      else
        a.threads = static_cast<int>(n);
    } else if (s == "--quiet")
      a.quiet = true;
    else if (s == "--verbose")
      a.verbose = true;
    else if (!s.empty() && s[0] == '-')
      a.error = "unknown option '" + s + "'";
    else if (a.target.empty())
      a.target = s;
    else
      a.error = "unexpected argument '" + s + "'";
    if (!a.error.empty()) break;
  }
  return a;
}

void print_diagnostics(const std::vector<Diagnostic>& d) {
  for (const auto& x : d) std::cerr << x.str() << "\n";
  std::cerr << d.size() << (d.size() == 1 ? " problem" : " problems") << " found\n";
}

int cmd_plugins(const Args& a) {
  PluginRegistry reg(standard_search_paths(a.ov.plugin_paths, {}));
  reg.set_probe_loads(true);
  register_builtins(&reg);
  std::vector<std::string> errors;
  auto plugins = reg.discover(&errors);
  std::cout << "search paths:\n";
  for (const auto& p : reg.search_paths()) std::cout << "  " << p << "\n";
  std::cout << "plugins:\n";
  for (const auto* p : plugins) {
    std::cout << "  " << p->name << " " << p->version << "  (" << p->path << ")\n";
    if (!p->description.empty() || !p->licence.empty())
      std::cout << "    " << (p->description.empty() ? "(no description)" : p->description)
                << (p->licence.empty() ? "" : "  [licence " + p->licence + "]") << "\n";
    for (const auto& c : p->classes)
      std::cout << "      " << c.contract.name << ": " << c.contract.doc << "\n";
  }
  for (const auto& e : errors) std::cout << "  refused: " << e << "\n";
  // A refused plugin is a broken installation or build: scripts and CI see it in the exit status.
  if (!errors.empty()) {
    std::cerr << "trailscope plugins: " << errors.size()
              << (errors.size() == 1 ? " plugin file was" : " plugin files were")
              << " refused (listed above with what to change)\n";
    return kExitFailure;
  }
  return kExitOk;
}

int cmd_inspect(const Args& a) {
  PluginRegistry reg(standard_search_paths(a.ov.plugin_paths, {}));
  reg.set_probe_loads(true);
  register_builtins(&reg);
  std::string err;
  const PluginInfo* p = reg.find(a.target, &err);
  if (!p) {
    std::cerr << "trailscope inspect: " << err << "\n";
    return kExitFailure;
  }
  std::cout << "plugin " << p->name << " " << p->version << "\n  file: " << p->path
            << "\n  description: " << (p->description.empty() ? "(none)" : p->description)
            << "\n  licence: " << (p->licence.empty() ? "(not stated)" : p->licence)
            << "\n  ABI: " << p->abi_major << "." << p->abi_minor
            << "\n  fingerprint: " << p->fingerprint << "\n";
  for (const auto& c : p->classes) {
    const NodeContract& k = c.contract;
    std::cout << "\nnode class " << k.name
              << (k.slow ? "  [slow: own thread in realtime mode]" : "") << "\n  " << k.doc << "\n";
    std::cout << "  inputs:\n";
    if (k.inputs.empty()) std::cout << "    (none: a source)\n";
    for (const auto& i : k.inputs) {
      std::cout << "    " << i.name << "  " << i.type_key << "  sync=" << to_string(i.sync);
      if (i.sync == SyncPolicy::kLatestBefore && i.max_age_ms > 0)
        std::cout << " max_age_ms=" << i.max_age_ms;
      if (i.sync == SyncPolicy::kQueue) std::cout << " queue_size=" << i.queue_size;
      std::cout << (i.required ? "  required" : "  optional") << "\n      " << i.doc << "\n";
    }
    std::cout << "  outputs:\n";
    for (const auto& o : k.outputs)
      std::cout << "    " << o.name << "  " << o.type_key << "\n      " << o.doc << "\n";
    std::cout << "  parameters:\n";
    for (const auto& s : k.params) {
      std::cout << "    " << s.name << "  " << to_string(s.type)
                << "  default=" << format_param(s.default_value);
      if (s.min || s.max)
        std::cout << "  range=[" << (s.min ? format_param(*s.min) : "-inf") << ", "
                  << (s.max ? format_param(*s.max) : "inf") << "]";
      if (!s.choices.empty()) {
        std::cout << "  choices={";
        for (size_t j = 0; j < s.choices.size(); ++j) std::cout << (j ? ", " : "") << s.choices[j];
        std::cout << "}";
      }
      std::cout << "\n      " << s.doc << "\n";
    }
  }
  return kExitOk;
}

int cmd_validate_or_run(Args a, bool run) {
  if (a.target.empty()) {
    std::cerr << "trailscope " << a.command << ": missing CONFIG\n"
              << (run ? kRunHelp : kValidateHelp);
    return kExitUsage;
  }
  if (run && !a.ov.output) a.ov.output = (fs::path("out") / fs::path(a.target).stem()).string();
  // No probe here: it would double the plugins' load time of every run
  // (docs/notes/2026-12-21-reliability.md); a crash while loading is named by the crash report.
  PluginRegistry reg({});
  register_builtins(&reg);
  ValidatedGraph graph;
  std::vector<Diagnostic> diags;
  if (!load_graph(a.target, a.ov, &reg, &graph, &diags)) {
    print_diagnostics(diags);
    return kExitUsage;
  }
  if (!a.bag.empty()) {
    // The bag writer is a plugin built with the ROS parts; this program never links ROS for it.
    std::string err;
    const PluginInfo* plugin = reg.find("sink_rosbag", &err);
    const NodeClassInfo* cls = plugin ? plugin->find_class("sink_rosbag") : nullptr;
    Params params;
    params.set("path", fs::absolute(a.bag).lexically_normal().string());
    if (!cls || !AddSinkBeside(&graph, "bag", "sink_rosbag", cls, params, &err)) {
      std::cerr << "trailscope " << a.command << ": --bag " << a.bag << ": "
                << (plugin ? err : err + " (the ROS parts are not built; see README, \"ROS\")")
                << "\n";
      return kExitUsage;
    }
  }
  if (!run) {
    std::cout << a.target << ": valid (" << graph.nodes.size() << " nodes)\n";
    return kExitOk;
  }
  RunOptions opt;
  opt.realtime = a.realtime;
  opt.threads = a.threads;
  opt.profile = a.profile;
  opt.check_packets = a.check_packets;  // or TRAILSCOPE_CHECK_PACKETS=1 (runner.h)
  opt.progress = !a.quiet;
  opt.stop = &stop_signal();
  const std::string out_dir = graph.variables["output"];
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    std::cerr << "trailscope run: cannot create output folder '" << out_dir << "': " << ec.message()
              << "\n";
    return kExitFailure;
  }
  opt.summary_path = (fs::path(out_dir) / "summary.json").string();
  // A summary left by an earlier run in this folder must not stand beside this run's outputs: it
  // goes now, and this run's own is written at its end, whatever the end.
  if (fs::remove(opt.summary_path, ec); ec) {
    std::cerr << "trailscope run: cannot remove the earlier " << opt.summary_path << ": "
              << ec.message() << "\n";
    return kExitFailure;
  }
  // From here on a crash, a second Ctrl-C or a hung node still leaves a summary.json saying so.
  install_crash_report(opt.summary_path);
  install_stop_signals();
  Runner runner(std::move(graph), opt);
  std::string err;
  if (!runner.configure(&err)) {
    log_error(err);
    RunResult failed;
    failed.ok = false, failed.error = err;
    std::string summary_err;
    if (!write_summary(opt.summary_path, failed, &summary_err)) log_error(summary_err);
    return kExitFailure;
  }
  RunResult r = runner.run();
  if (r.interrupted) {
    log_warning(r.error + "; outputs finished in " + out_dir);
    return 128 + r.interrupted;  // what a shell reports for a process ended by the signal
  }
  if (!r.ok) {
    log_error(r.error);
    log_error("run failed after " + std::to_string(r.frames) +
              " frames; outputs written so far are in " + out_dir);
    return kExitFailure;
  }
  if (!a.quiet) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%lld frames, %lld keyframes, %lld dropped in %.1f s (%.1f fps)",
                  static_cast<long long>(r.frames), static_cast<long long>(r.keyframes),
                  static_cast<long long>(r.dropped), r.wall_s,
                  r.wall_s > 0 ? r.frames / r.wall_s : 0.0);
    log_info(buf);
    log_info("outputs in " + out_dir +
             " (frames.jsonl, trajectory.txt, keyframes.jsonl, overlay.mp4, summary.json)");
  }
  return kExitOk;
}

// trailscope fly: the config as a closed-loop flight graph (flight_graph.h), run in replay (or
// --realtime) like `run`.
int cmd_fly(Args a) {
  if (a.target.empty() || a.scenario.empty() || !a.world_seed || !(a.length_m > 0) ||
      !a.ov.output) {
    std::cerr << "trailscope fly: CONFIG, --scenario, --seed, --length and --output are needed\n"
              << kFlyHelp;
    return kExitUsage;
  }
  const std::string out_dir = fs::absolute(*a.ov.output).lexically_normal().string();
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) {
    std::cerr << "trailscope fly: cannot create output folder '" << out_dir << "': " << ec.message()
              << "\n";
    return kExitFailure;
  }
  // The rendered camera: trailsim's camera_for_size (fx = fy = 500 W / 640, principal point at the
  // image centre); source_trailsim_live refuses a graph camera of another size.
  CameraModel cam;
  cam.width = a.width, cam.height = a.height;
  cam.fx = cam.fy = 500.0 * a.width / 640.0;
  cam.cx = a.width / 2.0, cam.cy = a.height / 2.0;
  const std::string cam_path = (fs::path(out_dir) / "camera.yaml").string();
  std::string err;
  if (!save_camera_ros(cam_path, cam, &err)) {
    std::cerr << "trailscope fly: " << err << "\n";
    return kExitFailure;
  }
  // The config as `run` would read it (${input} = the output folder, which holds no sequence: the
  // source is replaced and depth_oracle reads the source's gt_* ports instead).
  GraphOverrides ov = a.ov;
  ov.input = out_dir, ov.camera = cam_path, ov.output = out_dir;
  if (a.graph_seed) ov.seed = *a.graph_seed;
  const std::vector<std::string> sets = ov.sets;
  ov.sets.clear();  // applied to the flight graph, where the controller and scorer exist too
  PluginRegistry reg({});
  register_builtins(&reg);
  ValidatedGraph run_graph;
  std::vector<Diagnostic> diags;
  if (!load_graph(a.target, ov, &reg, &run_graph, &diags)) {
    print_diagnostics(diags);
    return kExitUsage;
  }
  FlightSpec spec;
  spec.scenario = a.scenario, spec.world_seed = *a.world_seed, spec.length_m = a.length_m;
  spec.width = a.width, spec.height = a.height, spec.config = a.target;
  // --realtime: simulated realtime (the source charges each frame's measured pipeline time as the
  // delay of its command and skips the frames meanwhile) on the replay scheduler, so that the
  // renderer's own cost never slows the simulated camera.
  spec.simulated_realtime = a.realtime;
  a.realtime = false;
  std::string yaml;
  if (!MakeFlightGraph(run_graph, spec, &yaml, &err)) {
    std::cerr << "trailscope fly: " << a.target << ": " << err << "\n";
    return kExitUsage;
  }
  const std::string graph_path = (fs::path(out_dir) / "flight_graph.yaml").string();
  {
    std::ofstream g(graph_path, std::ios::trunc);
    g << yaml;
    if (!g) {
      std::cerr << "trailscope fly: cannot write " << graph_path << "\n";
      return kExitFailure;
    }
  }
  a.target = graph_path;
  a.ov.input.reset();
  a.ov.camera = cam_path;
  a.ov.output = out_dir;
  a.ov.seed.reset();  // the flight graph holds the graph seed
  a.ov.sets = sets;
  const int rc = cmd_validate_or_run(a, true);
  if (rc == kExitOk && !fs::exists(fs::path(out_dir) / "flight.json")) {
    log_error("the flight ended without flight.json in " + out_dir);
    return kExitFailure;
  }
  if (rc == kExitOk && !a.quiet) {
    std::ifstream f(fs::path(out_dir) / "flight.json");
    std::string line, summary;
    while (std::getline(f, line))
      for (const char* key : {"\"distance_m\"", "\"end_reason\"", "\"time_s\""})
        if (line.find(key) != std::string::npos) {
          std::string item = line.substr(line.find_first_not_of(' '));
          if (!item.empty() && item.back() == ',') item.pop_back();
          summary += (summary.empty() ? "" : ", ") + item;
        }
    log_info("flight: " + summary + " (flight.json)");
  }
  return rc;
}

// Frames, keyframe images and their copies (0.3-2.5 MB each) come and go every frame. With glibc's
// defaults each is a fresh mmap, or the heap top is given back and faulted in again, and the page
// faults cost more than some of the work done on them
// (docs/notes/2026-12-22-realtime-page-faults.md). They stay in the heap instead: no mmap below 32
// MB, trimmed only past 256 MB free at the top.
void KeepImageBuffersInTheHeap() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  KeepImageBuffersInTheHeap();
#ifdef TRAILSCOPE_HAS_ROS
  trailscope::ros1::RegisterBagFormat();  // source_video reads --input flight.bag
#endif
  Args a = parse(argc, argv);
  if (a.command.empty() || a.command == "-h" || a.command == "--help" || a.command == "help") {
    std::cout << kMainHelp;
    return a.command.empty() ? kExitUsage : kExitOk;
  }
  const char* help = a.command == "run"        ? kRunHelp
                     : a.command == "fly"      ? kFlyHelp
                     : a.command == "validate" ? kValidateHelp
                     : a.command == "plugins"  ? kPluginsHelp
                     : a.command == "inspect"  ? kInspectHelp
                                               : nullptr;
  if (a.command == "eval") {
    return trailscope::eval::RunEvalCommand(argc - 1, argv + 1);
  }
  if (!help) {
    std::cerr << "trailscope: unknown command '" << a.command << "'\n" << kMainHelp;
    return kExitUsage;
  }
  if (a.help) {
    std::cout << help;
    return kExitOk;
  }
  if (!a.error.empty()) {
    std::cerr << "trailscope " << a.command << ": " << a.error << "\n" << help;
    return kExitUsage;
  }
  set_log_level(a.verbose ? LogLevel::kDebug : a.quiet ? LogLevel::kWarning : LogLevel::kInfo);
  if (!a.verbose) {
    // OpenCV's and FFmpeg's own console lines (six of them before our message on a bad video:
    // "moov atom not found", GStreamer fallbacks) say nothing ours does not; --verbose or the
    // variables themselves bring them back.
    setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);  // AV_LOG_QUIET
    if (!std::getenv("OPENCV_LOG_LEVEL"))
      cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  }
  // A plugin that crashes while it is loaded is named (crash_report.h); `run` adds its summary.
  install_crash_report("");
  // Replay pins library threads before any plugin's OpenMP runtime starts (conventions.md,
  // determinism).
  if (!a.realtime) setenv("OMP_NUM_THREADS", "1", 1);
  if (a.command == "plugins") return cmd_plugins(a);
  if (a.command == "inspect") {
    if (a.target.empty()) {
      std::cerr << "trailscope inspect: missing PLUGIN\n" << kInspectHelp;
      return kExitUsage;
    }
    return cmd_inspect(a);
  }
  if (a.command == "fly") return cmd_fly(a);
  return cmd_validate_or_run(a, a.command == "run");
}
