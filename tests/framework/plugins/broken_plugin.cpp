// Deliberately broken plugins for the loader tests; BROKEN_KIND selects the defect at compile time.
#include <trailscope/packets.h>
#include <trailscope/plugin.h>

#include <stdexcept>

using namespace trailscope;

#if BROKEN_KIND == 8
namespace trailscope {
void NotInTheHost(const std::string& why);  // declared, defined nowhere
}
#endif

namespace {

class Passthrough : public Node {
 public:
  static NodeContract contract() {
    NodeContract c;
    c.name = "passthrough";
    c.doc = "frames in, frames out";
    c.input<Frame>("frames", "frames", SyncPolicy::kTrigger);
    c.output<Frame>("frames_out", "frames");
    return c;
  }
  Passthrough() {
#if BROKEN_KIND == 5
    throw std::runtime_error("constructor refuses to run");
#endif
  }
#if BROKEN_KIND == 7 || BROKEN_KIND == 8
  // A call into a function the host does not have: Params::get_bool as the old libstdc++ string
  // ABI mangles it (kind 7, built with -D_GLIBCXX_USE_CXX11_ABI=0), or one that exists nowhere.
  Status configure(const Params& p, NodeContext&) override {
#if BROKEN_KIND == 7
    return p.get_bool("never") ? Status::Ok() : Status::Error("never");
#else
    (void)p;
    NotInTheHost("never");
    return Status::Ok();
#endif
  }
#else
  Status configure(const Params&, NodeContext&) override { return Status::Ok(); }
#endif
  Status process(Inputs&, Outputs&) override { return Status::Ok(); }
};

#if BROKEN_KIND == 6
// A static initialiser that crashes while the file is loaded (issue 18): the command line's probe
// must refuse the file by name. Kept in its own folder, which in-process tests never search.
struct CrashOnLoad {
  CrashOnLoad() {
    volatile int* volatile null = nullptr;  // volatile both: the write is done, and faults
    *null = 1;
  }
} g_crash_on_load;
#endif

}  // namespace

#define STR2(x) #x
#define STR(x) STR2(x)

#if BROKEN_KIND == 4
// Missing symbol: exports something else.
extern "C" __attribute__((visibility("default"))) int not_the_descriptor(void) { return 42; }
#else
extern "C" __attribute__((visibility("default"))) const TrailscopePluginDescriptor*
trailscope_plugin_descriptor(void) {
  static const TrailscopeNodeClass classes[] = {TRAILSCOPE_NODE_CLASS(Passthrough)};
  uint32_t size = sizeof(TrailscopePluginDescriptor), class_size = sizeof(TrailscopeNodeClass);
#if BROKEN_KIND == 1
  const uint32_t major = TRAILSCOPE_ABI_MAJOR + 1, minor = 0;
  const char* fp = TRAILSCOPE_BUILD_FINGERPRINT;
#elif BROKEN_KIND == 2
  const uint32_t major = TRAILSCOPE_ABI_MAJOR, minor = TRAILSCOPE_ABI_MINOR + 7;
  const char* fp = TRAILSCOPE_BUILD_FINGERPRINT;
#elif BROKEN_KIND == 3
  const uint32_t major = TRAILSCOPE_ABI_MAJOR, minor = TRAILSCOPE_ABI_MINOR;
  const char* fp = "gcc 1.0;cxx11abi=0;std=199711L;eigen=2.0.0;eigen_align=0;opencv=1.0.0";
#else
  const uint32_t major = TRAILSCOPE_ABI_MAJOR, minor = TRAILSCOPE_ABI_MINOR;
  const char* fp = TRAILSCOPE_BUILD_FINGERPRINT;
#endif
#if BROKEN_KIND == 9
  size = 8;  // a hand-made descriptor that stops after the ABI numbers
#elif BROKEN_KIND == 10
  class_size = 8;  // node classes shorter than three function pointers
#endif
  static const TrailscopePluginDescriptor d = {
      major, minor, size, class_size, 1, STR(PLUGIN_NAME), "0.0.1", nullptr, nullptr, fp, classes};
  return &d;
}
#endif
