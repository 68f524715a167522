#include <cxxabi.h>
#include <dlfcn.h>
#include <sys/wait.h>
#include <trailscope/host/crash_report.h>
#include <trailscope/host/log.h>
#include <trailscope/host/registry.h>
#include <trailscope/plugin.h>
#include <unistd.h>

#include <cctype>
#include <csignal>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <sstream>

#ifndef TRAILSCOPE_BUILD_PLUGIN_DIR
#define TRAILSCOPE_BUILD_PLUGIN_DIR ""
#endif
#ifndef TRAILSCOPE_BUILD_CORE_DIR
#define TRAILSCOPE_BUILD_CORE_DIR ""
#endif
#ifndef TRAILSCOPE_INSTALL_PLUGIN_SUBDIR
#define TRAILSCOPE_INSTALL_PLUGIN_SUBDIR "lib/trailscope/plugins"
#endif

namespace fs = std::filesystem;

namespace trailscope::host {

namespace {

// Loads the file in a child process first (issue 18): a static initialiser or descriptor that
// crashes or hangs then costs that file, not the program. Empty when the child loaded it cleanly.
std::string probe_in_child(const std::string& path) {
  const pid_t pid = fork();
  if (pid < 0) return {};  // no child to spare: load it here, as without the probe
  if (pid == 0) {
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) std::signal(sig, SIG_DFL);
    alarm(10);  // a file whose loading hangs is refused as killed by SIGALRM
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    void* sym = handle ? dlsym(handle, TRAILSCOPE_PLUGIN_SYMBOL_NAME) : nullptr;
    if (sym) reinterpret_cast<TrailscopePluginEntry>(sym)();
    _exit(0);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    return std::string("crashed while loading (its static initialisers or descriptor): ") +
           (WTERMSIG(status) == SIGALRM
                ? "did not finish within 10 s"
                : std::string("signal ") + std::to_string(WTERMSIG(status)) + " (" +
                      strsignal(WTERMSIG(status)) + ")");
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
    return "ended the process while loading (exit status " + std::to_string(WEXITSTATUS(status)) +
           ")";
  return {};
}

// The fields of a build fingerprint (fingerprint.h): the compiler first, then key=value pairs.
std::vector<std::pair<std::string, std::string>> FingerprintFields(const std::string& fp) {
  std::vector<std::pair<std::string, std::string>> out;
  std::stringstream ss(fp);
  std::string item;
  for (int i = 0; std::getline(ss, item, ';'); ++i) {
    const size_t eq = item.find('=');
    if (i == 0 && eq == std::string::npos)
      out.emplace_back("compiler", item);
    else if (eq != std::string::npos)
      out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
    else
      out.emplace_back(item, "");
  }
  return out;
}

// What to change in the plugin's build for one differing fingerprint field.
std::string FingerprintFix(const std::string& field, const std::string& host_value) {
  if (field == "compiler")
    return "build the plugin with the host's compiler (CMAKE_CXX_COMPILER: " + host_value + ")";
  if (field == "cxx11abi")
    return "build the plugin with the host's libstdc++ string ABI: -D_GLIBCXX_USE_CXX11_ABI=" +
           host_value + " (or no such define)";
  if (field == "std")
    return "build the plugin with the host's C++ standard (__cplusplus " + host_value +
           "; trailscope_add_plugin sets it: do not override CMAKE_CXX_STANDARD or pass -std=)";
  if (field == "eigen") return "build the plugin against Eigen " + host_value;
  if (field == "eigen_align")
    return "build the plugin with the host's Eigen alignment (EIGEN_MAX_ALIGN_BYTES " + host_value +
           "; the same -march/-mavx flags and EIGEN_* defines as the host)";
  if (field == "opencv") return "build the plugin against OpenCV " + host_value;
  return "build the plugin as the host was built";
}

// A loader message with each mangled C++ symbol (`_Z...`) followed by its C++ name.
std::string Demangled(const std::string& message) {
  auto ident = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '$';
  };
  std::string out;
  for (size_t i = 0; i < message.size();) {
    const bool starts = message.compare(i, 2, "_Z") == 0 && (i == 0 || !ident(message[i - 1]));
    if (!starts) {
      out += message[i++];
      continue;
    }
    size_t end = i;
    while (end < message.size() && ident(message[end])) ++end;
    const std::string symbol = message.substr(i, end - i);
    out += symbol;
    int status = 0;
    char* name = abi::__cxa_demangle(symbol.c_str(), nullptr, nullptr, &status);
    if (status == 0 && name) out += std::string(" (") + name + ")";
    std::free(name);
    i = end;
  }
  return out;
}

// The size of ABI 2.0's descriptor and node class: the least a plugin of this major may give.
// Fields of later minors lie past these and are read only when the plugin's sizes cover them.
constexpr size_t kMinDescriptorSize =
    offsetof(TrailscopePluginDescriptor, node_classes) + sizeof(void*);
constexpr size_t kMinNodeClassSize = offsetof(TrailscopeNodeClass, destroy) + sizeof(void*);

// What a plugin file's descriptor says of its ABI and build, read with lazy binding in a child
// process: a file whose C++ symbols do not all resolve (another libstdc++ ABI, another SDK) fails
// dlopen(RTLD_NOW) before its descriptor can be read, but its descriptor and fingerprint are plain
// C data, so the refusal can name the ABI or build difference instead of a mangled symbol. The
// child keeps the half-loaded file away from the host; nothing when it cannot be read. Only the
// ABI numbers are read from a descriptor of another major: the rest of its layout is unknown.
struct DescriptorHeader {
  uint32_t abi_major = 0, abi_minor = 0;
  std::string fingerprint;
};
std::optional<DescriptorHeader> ReadDescriptorLazily(const std::string& path) {
  int fds[2];
  if (pipe(fds) != 0) return std::nullopt;
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]), close(fds[1]);
    return std::nullopt;
  }
  if (pid == 0) {
    close(fds[0]);
    alarm(10);
    void* handle = dlopen(path.c_str(), RTLD_LAZY | RTLD_LOCAL);
    void* sym = handle ? dlsym(handle, TRAILSCOPE_PLUGIN_SYMBOL_NAME) : nullptr;
    const TrailscopePluginDescriptor* d =
        sym ? reinterpret_cast<TrailscopePluginEntry>(sym)() : nullptr;
    if (!d) _exit(1);
    std::string msg = std::to_string(d->abi_major) + " " + std::to_string(d->abi_minor) + " ";
    if (d->abi_major == TRAILSCOPE_ABI_MAJOR && d->struct_size >= kMinDescriptorSize &&
        d->fingerprint)
      msg += d->fingerprint;
    const ssize_t n = write(fds[1], msg.data(), msg.size());
    _exit(n == static_cast<ssize_t>(msg.size()) ? 0 : 1);
  }
  close(fds[1]);
  std::string text;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    text.append(buf, static_cast<size_t>(n));
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return std::nullopt;
  std::istringstream in(text);
  DescriptorHeader h;
  if (!(in >> h.abi_major >> h.abi_minor)) return std::nullopt;
  in.get();
  std::getline(in, h.fingerprint);
  return h;
}

// Where a plugin author finds this host's SDK: the CMake package next to the running
// libtrailscope_core.so, when it is an installed one.
std::string SdkHint() {
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&host_fingerprint), &info) == 0 || !info.dli_fname) return {};
  std::error_code ec;
  const fs::path dir =
      fs::weakly_canonical(info.dli_fname, ec).parent_path() / "cmake" / "trailscope";
  if (!fs::exists(dir / "trailscopeConfig.cmake", ec)) return {};
  return " (cmake -Dtrailscope_DIR=" + dir.string() + ")";
}

// Empty when the plugin's ABI numbers suit this host; else the refusal, with the fix.
std::string CheckAbi(uint32_t abi_major, uint32_t abi_minor) {
  const std::string host_abi =
      std::to_string(TRAILSCOPE_ABI_MAJOR) + "." + std::to_string(TRAILSCOPE_ABI_MINOR);
  if (abi_major < TRAILSCOPE_ABI_MAJOR)
    return "ABI major " + std::to_string(abi_major) + " differs from the host's " +
           std::to_string(TRAILSCOPE_ABI_MAJOR) +
           " (the plugin was built against an older SDK): rebuild the plugin against this SDK, "
           "trailscope ABI " +
           host_abi + SdkHint();
  if (abi_major > TRAILSCOPE_ABI_MAJOR)
    return "ABI major " + std::to_string(abi_major) + " differs from the host's " +
           std::to_string(TRAILSCOPE_ABI_MAJOR) +
           " (the plugin was built against a newer SDK): use a trailscope of ABI major " +
           std::to_string(abi_major) + ", or rebuild the plugin against this SDK, trailscope ABI " +
           host_abi + SdkHint();
  if (abi_minor > TRAILSCOPE_ABI_MINOR)
    return "ABI minor " + std::to_string(abi_minor) + " is newer than the host's " +
           std::to_string(TRAILSCOPE_ABI_MINOR) +
           ": use a trailscope at least as new as the SDK the plugin was built with";
  return {};
}

// Empty when the plugin's build matches the host's; else the refusal, naming every differing
// fingerprint field with both values and what to change.
std::string CheckBuild(const std::string& fp) {
  const std::string host = TRAILSCOPE_BUILD_FINGERPRINT;
  if (fp == host) return {};
  const auto plugin_fields = FingerprintFields(fp), host_fields = FingerprintFields(host);
  std::string diff;
  for (const auto& [field, host_value] : host_fields) {
    std::string plugin_value = "(missing)";
    for (const auto& [k, v] : plugin_fields)
      if (k == field) plugin_value = v;
    if (plugin_value == host_value) continue;
    diff += "\n    " + field + ": plugin '" + plugin_value + "', host '" + host_value +
            "': " + FingerprintFix(field, host_value);
  }
  if (diff.empty()) diff = "\n    (the fields are equal; their order or spelling differs)";
  return "build fingerprint differs:" + diff + "\n  plugin '" + fp + "'\n  host   '" + host + "'";
}

std::string CheckAbiAndBuild(const DescriptorHeader& h) {
  if (std::string bad = CheckAbi(h.abi_major, h.abi_minor); !bad.empty()) return bad;
  return CheckBuild(h.fingerprint);
}

}  // namespace

const char* host_fingerprint() { return TRAILSCOPE_BUILD_FINGERPRINT; }

const NodeClassInfo* PluginInfo::find_class(const std::string& node_class) const {
  for (const auto& c : classes)
    if (c.contract.name == node_class) return &c;
  return nullptr;
}

PluginRegistry::PluginRegistry(std::vector<std::string> search_paths)
    : paths_(std::move(search_paths)) {}

void PluginRegistry::add_builtin(PluginInfo info) {
  const std::string name = info.name;
  by_name_[name] = std::make_unique<PluginInfo>(std::move(info));
}

static std::string file_for(const std::string& dir, const std::string& name) {
  return (fs::path(dir) / ("libtrailscope_" + name + ".so")).string();
}

const PluginInfo* PluginRegistry::find(const std::string& name, std::string* error) {
  if (auto it = by_name_.find(name); it != by_name_.end()) return it->second.get();
  std::ostringstream tried;
  for (const auto& dir : paths_) {
    const std::string file = file_for(dir, name);
    log_debug("plugin '" + name + "': trying " + file);
    std::error_code ec;
    if (!fs::exists(file, ec)) {
      tried << "\n  " << file << " (not found)";
      continue;
    }
    return load_file(
        file, error);  // the first file found decides; a refused file is an error, not skipped
  }
  *error = "unknown plugin '" + name + "': no libtrailscope_" + name + ".so in the search paths" +
           tried.str();
  return nullptr;
}

const PluginInfo* PluginRegistry::load_file(const std::string& path, std::string* error) {
  std::error_code ec;
  const std::string canon = fs::weakly_canonical(path, ec).string();
  if (auto it = by_path_.find(canon); it != by_path_.end()) return it->second;
  if (auto it = failed_paths_.find(canon); it != failed_paths_.end()) {
    *error = it->second;
    return nullptr;
  }
  auto refuse = [&](const std::string& why) -> const PluginInfo* {
    *error = "plugin " + canon + " refused: " + why;
    failed_paths_[canon] = *error;
    return nullptr;
  };
  if (probe_loads_)
    if (std::string why = probe_in_child(canon); !why.empty()) return refuse(why);
  // Named in the report of a crash while loading (crash_report.h), when there was no probe.
  const std::string who = "plugin file " + canon;
  ActivityScope activity("loading", who.c_str(), -1);
  // Never dlclose: node objects, vtables and type info of a plugin must outlive every packet it
  // made.
  void* handle = dlopen(canon.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const std::string why = Demangled(dlerror());
    // A symbol that does not resolve is most often a plugin built for another ABI or with other
    // flags: its descriptor (C data) says which, and that is the refusal worth reading.
    if (why.find("undefined symbol") != std::string::npos)
      if (auto header = ReadDescriptorLazily(canon))
        if (std::string bad = CheckAbiAndBuild(*header); !bad.empty())
          return refuse(bad + "\n  (and so dlopen failed: " + why + ")");
    return refuse("dlopen failed: " + why);
  }
  dlerror();
  void* sym = dlsym(handle, TRAILSCOPE_PLUGIN_SYMBOL_NAME);
  if (!sym) return refuse(std::string("missing symbol '") + TRAILSCOPE_PLUGIN_SYMBOL_NAME + "'");
  const TrailscopePluginDescriptor* d = reinterpret_cast<TrailscopePluginEntry>(sym)();
  if (!d) return refuse("descriptor function returned null");
  // The ABI numbers first: they are the only fields at known offsets in a descriptor of another
  // major (plugin.h).
  if (std::string bad = CheckAbi(d->abi_major, d->abi_minor); !bad.empty()) return refuse(bad);
  if (d->struct_size < kMinDescriptorSize)
    return refuse("descriptor is " + std::to_string(d->struct_size) + " bytes, less than ABI " +
                  std::to_string(TRAILSCOPE_ABI_MAJOR) + ".0's " +
                  std::to_string(kMinDescriptorSize) +
                  ": it was not made by TRAILSCOPE_PLUGIN; rebuild the plugin against this SDK");
  const std::string fp = d->fingerprint ? d->fingerprint : "";
  if (std::string bad = CheckBuild(fp); !bad.empty()) return refuse(bad);
  if (!d->name || !*d->name) return refuse("descriptor has no plugin name");
  const std::string stem = fs::path(canon).filename().string();
  const std::string expected = "libtrailscope_" + std::string(d->name) + ".so";
  if (stem != expected)
    return refuse("descriptor names plugin '" + std::string(d->name) + "', file should be " +
                  expected);

  auto info = std::make_unique<PluginInfo>();
  info->name = d->name, info->version = d->version ? d->version : "", info->path = canon;
  info->description = d->description ? d->description : "";
  info->licence = d->licence ? d->licence : "";
  info->fingerprint = fp, info->abi_major = d->abi_major, info->abi_minor = d->abi_minor;
  if (d->num_node_classes == 0 || !d->node_classes) return refuse("exports no node classes");
  if (d->node_class_size < kMinNodeClassSize)
    return refuse(
        "node classes are " + std::to_string(d->node_class_size) + " bytes each, less than ABI " +
        std::to_string(TRAILSCOPE_ABI_MAJOR) + ".0's " + std::to_string(kMinNodeClassSize) +
        ": it was not made by TRAILSCOPE_NODE_CLASS; rebuild the plugin against this SDK");
  for (uint32_t i = 0; i < d->num_node_classes; ++i) {
    // Stepped by the plugin's own node_class_size: a later minor's node class is longer.
    const TrailscopeNodeClass cls = *reinterpret_cast<const TrailscopeNodeClass*>(
        reinterpret_cast<const char*>(d->node_classes) + size_t{i} * d->node_class_size);
    if (!cls.describe || !cls.create || !cls.destroy)
      return refuse("node class " + std::to_string(i) + " is incomplete");
    NodeClassInfo nc;
    char buf[2048] = {0};
    if (cls.describe(&nc.contract, buf, sizeof buf) != 0)
      return refuse("describe of node class " + std::to_string(i) + " failed: " + buf);
    if (auto problem = nc.contract.check(); !problem.empty())
      return refuse("contract of node class '" + nc.contract.name + "': " + problem);
    const std::string where = canon, cname = nc.contract.name;
    nc.create = [cls, where, cname](std::string* err) -> Node* {
      char ebuf[2048] = {0};
      void* p = cls.create(ebuf, sizeof ebuf);
      if (!p) *err = "plugin " + where + ": create of node class '" + cname + "' failed: " + ebuf;
      return static_cast<Node*>(p);
    };
    nc.destroy = [cls](Node* n) { cls.destroy(n); };
    info->classes.push_back(std::move(nc));
  }
  const PluginInfo* raw = info.get();
  if (by_name_.count(info->name)) {
    *error = "plugin '" + info->name + "' at " + canon + " is already loaded from " +
             by_name_[info->name]->path;
    failed_paths_[canon] = *error;
    return nullptr;
  }
  by_path_[canon] = raw;
  by_name_[info->name] = std::move(info);
  log_debug("loaded plugin '" + raw->name + "' " + raw->version + " from " + canon);
  return raw;
}

std::vector<const PluginInfo*> PluginRegistry::discover(std::vector<std::string>* errors) {
  std::vector<const PluginInfo*> out;
  std::map<std::string, bool> seen;
  for (const auto& kv : by_name_)
    if (kv.second->path == "built-in") out.push_back(kv.second.get()), seen[kv.first] = true;
  for (const auto& dir : paths_) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string f = e.path().filename().string();
      if (f.rfind("libtrailscope_", 0) == 0 && e.path().extension() == ".so")
        files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      const std::string name = f.stem().string().substr(std::string("libtrailscope_").size());
      if (seen[name]) continue;  // an earlier path wins, as in find()
      std::string err;
      if (const PluginInfo* p = load_file(f.string(), &err))
        out.push_back(p), seen[name] = true;
      else if (errors)
        errors->push_back(err);
    }
  }
  return out;
}

// The folder of the libtrailscope_core.so this process runs, empty when unknown.
static std::string CoreLibraryDir() {
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&host_fingerprint), &info) == 0 || !info.dli_fname) return {};
  std::error_code ec;
  return fs::weakly_canonical(info.dli_fname, ec).parent_path().string();
}

static std::string exe_dir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return {};
  buf[n] = 0;
  return fs::path(buf).parent_path().string();
}

std::vector<std::string> standard_search_paths(const std::vector<std::string>& cli_paths,
                                               const std::vector<std::string>& graph_paths) {
  std::vector<std::string> out;
  for (const auto& p : cli_paths) out.push_back(fs::absolute(p).string());
  if (const char* env = std::getenv("TRAILSCOPE_PLUGIN_PATH")) {
    std::stringstream ss(env);
    std::string item;
    while (std::getline(ss, item, ':'))
      if (!item.empty()) out.push_back(fs::absolute(item).string());
  }
  for (const auto& p : graph_paths) out.push_back(p);
  // The build tree only for a process that runs the build tree's own core library: an installed
  // trailscope (or a program linked against the installed SDK) must find the installed plugins,
  // never the copies of the build it was installed from.
  const std::string build_dir = TRAILSCOPE_BUILD_PLUGIN_DIR;
  std::error_code ec;
  if (!build_dir.empty() && fs::is_directory(build_dir, ec) &&
      CoreLibraryDir() == fs::weakly_canonical(TRAILSCOPE_BUILD_CORE_DIR, ec).string())
    out.push_back(build_dir);
  if (const std::string dir = exe_dir(); !dir.empty())
    out.push_back((fs::path(dir).parent_path() / TRAILSCOPE_INSTALL_PLUGIN_SUBDIR).string());
  return out;
}

}  // namespace trailscope::host
