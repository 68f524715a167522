// Host side: finding, loading and checking plugins, and the built-in node classes. Plugins are
// opened with dlopen(RTLD_NOW | RTLD_LOCAL) and never closed.
#pragma once

#include <trailscope/contract.h>
#include <trailscope/node.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace trailscope::host {

struct NodeClassInfo {
  NodeContract contract;
  std::function<Node*(std::string* error)> create;
  std::function<void(Node*)> destroy;
};

struct PluginInfo {
  std::string name, version, path;   // path is "built-in" for the framework's own nodes
  std::string description, licence;  // empty when the plugin states none
  std::string fingerprint;
  uint32_t abi_major = 0, abi_minor = 0;
  std::vector<NodeClassInfo> classes;
  const NodeClassInfo* find_class(const std::string& node_class) const;
};

// The fingerprint of the host, to compare with a plugin's.
const char* host_fingerprint();

class PluginRegistry {
 public:
  // Search paths in order (docs/architecture.md, "Plugins"): --plugin-path,
  // $TRAILSCOPE_PLUGIN_PATH, the graph's plugin_paths, the build tree (only for a process running
  // the build tree's core), the install prefix's lib/trailscope/plugins. See search_paths().
  explicit PluginRegistry(std::vector<std::string> search_paths);

  // The plugin called `name`: a built-in, or libtrailscope_<name>.so in the first search path that
  // has it. Null with a message (naming every path tried, or why the file was refused) when it
  // cannot be had.
  const PluginInfo* find(const std::string& name, std::string* error);
  // Loads one plugin file and checks it: ABI major equal, minor not newer than the host,
  // fingerprint equal, every node class describable with a well-formed contract.
  const PluginInfo* load_file(const std::string& path, std::string* error);
  // Every plugin in the search paths (and the built-ins); problems with individual files go to
  // *errors.
  std::vector<const PluginInfo*> discover(std::vector<std::string>* errors);

  const std::vector<std::string>& search_paths() const { return paths_; }
  void set_search_paths(std::vector<std::string> paths) { paths_ = std::move(paths); }
  void add_builtin(PluginInfo info);
  // Load every file in a child process first, so that a crashing static initialiser refuses that
  // file with its name instead of killing the program. Costs a fork per file; off by default
  // (in-process tests), on in the command line.
  void set_probe_loads(bool on) { probe_loads_ = on; }

 private:
  bool probe_loads_ = false;
  std::vector<std::string> paths_;
  std::map<std::string, std::unique_ptr<PluginInfo>> by_name_;  // loaded, by plugin name
  std::map<std::string, const PluginInfo*> by_path_;            // loaded, by canonical file path
  std::map<std::string, std::string> failed_paths_;             // refused files and why
};

// The standard search order, given the command line's and the graph's paths (graph paths already
// absolute).
std::vector<std::string> standard_search_paths(const std::vector<std::string>& cli_paths,
                                               const std::vector<std::string>& graph_paths);

// The built-in node classes (source_video, sink_run), registered explicitly (no static
// self-registration).
void register_builtins(PluginRegistry* registry);

}  // namespace trailscope::host
