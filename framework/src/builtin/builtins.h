#pragma once

#include <trailscope/host/registry.h>

namespace trailscope::builtin {

template <class N>
host::NodeClassInfo make_builtin_class() {
  host::NodeClassInfo info;
  info.contract = N::contract();
  info.create = [](std::string*) -> Node* { return new N(); };
  info.destroy = [](Node* n) { delete n; };
  return info;
}

host::NodeClassInfo source_video_class();
host::NodeClassInfo sink_run_class();

}  // namespace trailscope::builtin
