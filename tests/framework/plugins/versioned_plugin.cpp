// A plugin built against a frozen copy of an earlier SDK's plugin.h (tests/framework/frozen_sdk):
// its include path puts that copy before the framework's own, so the descriptor it exports has the
// layout and ABI numbers of that version. UNRESOLVED adds a call into a function the host lacks,
// so dlopen(RTLD_NOW) fails and the host must read the descriptor lazily.
#include <trailscope/packets.h>
#include <trailscope/plugin.h>

#include <string>

#ifdef UNRESOLVED
namespace trailscope {
void NotInTheHost(const std::string& why);  // declared, defined nowhere
}
#endif

namespace {

class Versioned : public trailscope::Node {
 public:
  static trailscope::NodeContract contract() {
    trailscope::NodeContract c;
    c.name = "versioned";
    c.doc = "frames in, frames out";
    c.input<trailscope::Frame>("frames", "frames", trailscope::SyncPolicy::kTrigger);
    c.output<trailscope::Frame>("frames_out", "frames");
    return c;
  }
  trailscope::Status configure(const trailscope::Params&, trailscope::NodeContext&) override {
#ifdef UNRESOLVED
    trailscope::NotInTheHost("never");
#endif
    return trailscope::Status::Ok();
  }
  trailscope::Status process(trailscope::Inputs&, trailscope::Outputs&) override {
    return trailscope::Status::Ok();
  }
};

}  // namespace

#define STR2(x) #x
#define STR(x) STR2(x)

#ifdef TRAILSCOPE_PLUGIN_WITH_INFO
TRAILSCOPE_PLUGIN_WITH_INFO(STR(PLUGIN_NAME), "0.2.0", "built from a frozen SDK header", "MIT",
                            TRAILSCOPE_NODE_CLASS(Versioned))
#else
TRAILSCOPE_PLUGIN(STR(PLUGIN_NAME), "0.1.0", TRAILSCOPE_NODE_CLASS(Versioned))
#endif
