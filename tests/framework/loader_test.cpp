// The plugin loader: a good plugin loads; broken ones are refused with a message naming the plugin
// path and both values (architecture.md, "Plugins").
#include <gtest/gtest.h>
#include <trailscope/host/registry.h>
#include <trailscope/plugin.h>

#include <opencv2/core/version.hpp>
#include <string>

using namespace trailscope;
using namespace trailscope::host;

namespace {

std::string broken(const std::string& name) {
  return std::string(TEST_PLUGIN_DIR) + "/broken/libtrailscope_" + name + ".so";
}

std::string refuse_message(const std::string& name) {
  PluginRegistry reg({});
  std::string err;
  EXPECT_EQ(reg.load_file(broken(name), &err), nullptr) << name << " should be refused";
  return err;
}

TEST(Loader, GoodPluginLoadsWithItsNodeClasses) {
  PluginRegistry reg({TEST_PLUGIN_DIR});
  std::string err;
  const PluginInfo* p = reg.find("test_nodes", &err);
  ASSERT_NE(p, nullptr) << err;
  EXPECT_EQ(p->version, "1.2.3");
  EXPECT_EQ(p->description, "nodes for the framework tests");
  EXPECT_EQ(p->licence, "MIT");
  EXPECT_EQ(p->abi_major, uint32_t{TRAILSCOPE_ABI_MAJOR});
  EXPECT_EQ(p->fingerprint, host_fingerprint());
  ASSERT_EQ(p->classes.size(), 9u);
  EXPECT_TRUE(p->find_class("feedback_source")->contract.is_source());  // inputs, no trigger
  EXPECT_NE(p->find_class("joiner"), nullptr);
  EXPECT_NE(p->find_class("random_estimator"), nullptr);
  EXPECT_TRUE(p->find_class("slow_node")->contract.slow);
  std::string cerr;
  Node* n = p->find_class("random_estimator")->create(&cerr);
  ASSERT_NE(n, nullptr) << cerr;
  p->find_class("random_estimator")->destroy(n);
  // Found again by name without reloading.
  EXPECT_EQ(reg.find("test_nodes", &err), p);
}

TEST(Loader, WrongAbiMajorIsRefusedNamingPathAndBothValues) {
  const std::string e = refuse_message("bad_abi");
  EXPECT_NE(e.find(broken("bad_abi")), std::string::npos) << e;
  EXPECT_NE(e.find("ABI major " + std::to_string(TRAILSCOPE_ABI_MAJOR + 1)), std::string::npos)
      << e;
  EXPECT_NE(e.find("host's " + std::to_string(TRAILSCOPE_ABI_MAJOR)), std::string::npos) << e;
  EXPECT_NE(
      e.find("(the plugin was built against a newer SDK): use a trailscope of ABI major " +
             std::to_string(TRAILSCOPE_ABI_MAJOR + 1) + ", or rebuild the plugin against this SDK"),
      std::string::npos)
      << e;
}

std::string frozen(const std::string& name) {
  return std::string(TEST_PLUGIN_DIR) + "/frozen_sdk/libtrailscope_" + name + ".so";
}

// The fix for a plugin of an older major, as the refusal must say it.
const std::string kRebuildAbi1 =
    "ABI major 1 differs from the host's " + std::to_string(TRAILSCOPE_ABI_MAJOR) +
    " (the plugin was built against an older SDK): rebuild the plugin against this SDK, "
    "trailscope ABI " +
    std::to_string(TRAILSCOPE_ABI_MAJOR) + "." + std::to_string(TRAILSCOPE_ABI_MINOR);

TEST(Loader, APluginOfAbiMajor1IsRefusedWithTheFixNotACrash) {
  // Built against tests/framework/frozen_sdk/abi_1_0: the descriptor has no struct_size, and its
  // name, version and fingerprint sit where major 2 has other fields. Only the ABI numbers may be
  // read from it.
  PluginRegistry reg({});
  std::string err;
  EXPECT_EQ(reg.load_file(frozen("abi_1_0"), &err), nullptr);
  EXPECT_EQ(err, "plugin " + frozen("abi_1_0") + " refused: " + kRebuildAbi1) << err;
}

TEST(Loader, APluginOfAbiMajor1WhoseSymbolsDoNotResolveIsRefusedForItsMajor) {
  // dlopen(RTLD_NOW) fails; the descriptor read lazily in a child names the major, and reads none
  // of the fields whose offsets major 1 does not share.
  PluginRegistry reg({});
  std::string err;
  EXPECT_EQ(reg.load_file(frozen("abi_1_0_unresolved"), &err), nullptr);
  EXPECT_EQ(err.rfind("plugin " + frozen("abi_1_0_unresolved") + " refused: " + kRebuildAbi1, 0),
            0u)
      << err;
  EXPECT_NE(err.find("\n  (and so dlopen failed: "), std::string::npos) << err;
  EXPECT_NE(err.find("(trailscope::NotInTheHost("), std::string::npos) << err;
}

TEST(Loader, APluginOfAbiMajor2IsRefusedWithTheFix) {
  // Built against tests/framework/frozen_sdk/abi_2_0: the descriptor reads as 3.0's, but the
  // packets it was built with are older (TrailEstimate::obstacles_data_seq came with major 3).
  PluginRegistry reg({});
  std::string err;
  EXPECT_EQ(reg.load_file(frozen("abi_2_0"), &err), nullptr);
  EXPECT_EQ(err, "plugin " + frozen("abi_2_0") + " refused: ABI major 2 differs from the host's " +
                     std::to_string(TRAILSCOPE_ABI_MAJOR) +
                     " (the plugin was built against an older SDK): rebuild the plugin against "
                     "this SDK, trailscope ABI " +
                     std::to_string(TRAILSCOPE_ABI_MAJOR) + "." +
                     std::to_string(TRAILSCOPE_ABI_MINOR))
      << err;
}

TEST(Loader, APluginOfAbi3_0LoadsWithItsDescriptionAndLicence) {
  // Built against tests/framework/frozen_sdk/abi_3_0: every later minor of major 3 must load it.
  PluginRegistry reg({});
  std::string err;
  const PluginInfo* p = reg.load_file(frozen("abi_3_0"), &err);
  ASSERT_NE(p, nullptr) << err;
  EXPECT_EQ(p->name, "abi_3_0");
  EXPECT_EQ(p->version, "0.2.0");
  EXPECT_EQ(p->description, "built from a frozen SDK header");
  EXPECT_EQ(p->licence, "MIT");
  EXPECT_EQ(p->abi_major, 3u);
  EXPECT_EQ(p->abi_minor, 0u);
  ASSERT_EQ(p->classes.size(), 1u);
  EXPECT_EQ(p->classes[0].contract.name, "versioned");
  std::string cerr;
  Node* n = p->classes[0].create(&cerr);
  ASSERT_NE(n, nullptr) << cerr;
  p->classes[0].destroy(n);
}

TEST(Loader, AShortDescriptorOrNodeClassIsRefusedNotRead) {
  std::string e = refuse_message("short_descriptor");
  EXPECT_NE(e.find("refused: descriptor is 8 bytes, less than ABI " +
                   std::to_string(TRAILSCOPE_ABI_MAJOR) +
                   ".0's 72: it was not made by "
                   "TRAILSCOPE_PLUGIN; rebuild the plugin against this SDK"),
            std::string::npos)
      << e;
  e = refuse_message("short_node_class");
  EXPECT_NE(e.find("refused: node classes are 8 bytes each, less than ABI " +
                   std::to_string(TRAILSCOPE_ABI_MAJOR) + ".0's 24"),
            std::string::npos)
      << e;
}

TEST(Loader, APluginWithoutDescriptionOrLicenceLoadsWithBothEmpty) {
  PluginRegistry reg({});
  std::string err;
  const PluginInfo* p = reg.load_file(broken("throw_create"), &err);  // null description, licence
  ASSERT_NE(p, nullptr) << err;
  EXPECT_EQ(p->description, "");
  EXPECT_EQ(p->licence, "");
}

TEST(Loader, NewerMinorIsRefused) {
  const std::string e = refuse_message("new_minor");
  EXPECT_NE(e.find(broken("new_minor")), std::string::npos) << e;
  EXPECT_NE(e.find("ABI minor " + std::to_string(TRAILSCOPE_ABI_MINOR + 7)), std::string::npos)
      << e;
  EXPECT_NE(e.find("host's " + std::to_string(TRAILSCOPE_ABI_MINOR)), std::string::npos) << e;
}

TEST(Loader, FingerprintMismatchIsRefusedNamingBoth) {
  const std::string e = refuse_message("bad_fingerprint");
  EXPECT_NE(e.find(broken("bad_fingerprint")), std::string::npos) << e;
  EXPECT_NE(e.find("eigen=2.0.0"), std::string::npos) << e;
  EXPECT_NE(e.find(host_fingerprint()), std::string::npos) << e;
}

TEST(Loader, FingerprintMismatchNamesEachDifferingFieldAndWhatToChange) {
  const std::string e = refuse_message("bad_fingerprint");
  const std::string standard = std::to_string(__cplusplus) + "L";
  EXPECT_NE(e.find("    std: plugin '199711L', host '" + standard +
                   "': build the plugin with the host's C++ standard"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("    cxx11abi: plugin '0', host '1': build the plugin with the host's "
                   "libstdc++ string ABI: -D_GLIBCXX_USE_CXX11_ABI=1"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("    eigen: plugin '2.0.0', host '"), std::string::npos) << e;
  EXPECT_NE(e.find("    opencv: plugin '1.0.0', host '" CV_VERSION
                   "': build the plugin against OpenCV " CV_VERSION),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("    compiler: plugin 'gcc 1.0', host '"), std::string::npos) << e;
}

TEST(Loader, APluginOfTheOldStringAbiIsRefusedAsAnAbiDifferenceNotASymbol) {
  // dlopen(RTLD_NOW) fails on its first unresolved symbol; the descriptor, read with lazy binding
  // in a child, says why.
  const std::string e = refuse_message("old_string_abi");
  EXPECT_NE(e.find(broken("old_string_abi")), std::string::npos) << e;
  EXPECT_NE(e.find("build fingerprint differs:\n    cxx11abi: plugin '0', host '1': build the "
                   "plugin with the host's libstdc++ string ABI: -D_GLIBCXX_USE_CXX11_ABI=1"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("(and so dlopen failed: "), std::string::npos) << e;
  EXPECT_NE(e.find("(trailscope::Params::get_bool("), std::string::npos) << e;  // demangled
}

TEST(Loader, AnUnresolvedSymbolIsNamedInCxx) {
  const std::string e = refuse_message("undefined_symbol");
  EXPECT_NE(e.find("dlopen failed: "), std::string::npos) << e;
  EXPECT_NE(e.find("undefined symbol: _ZN10trailscope12NotInTheHost"), std::string::npos) << e;
  EXPECT_NE(e.find(" (trailscope::NotInTheHost(std::__cxx11::basic_string<char, "
                   "std::char_traits<char>, std::allocator<char> > const&))"),
            std::string::npos)
      << e;
}

TEST(Loader, MissingSymbolIsRefused) {
  const std::string e = refuse_message("no_symbol");
  EXPECT_NE(e.find(broken("no_symbol")), std::string::npos) << e;
  EXPECT_NE(e.find("missing symbol 'trailscope_plugin_descriptor'"), std::string::npos) << e;
}

TEST(Loader, ThrowingCreateIsAnErrorNamingPluginAndMessage) {
  PluginRegistry reg({});
  std::string err;
  const PluginInfo* p = reg.load_file(broken("throw_create"), &err);
  ASSERT_NE(p, nullptr) << err;  // describe works; create is what throws
  std::string cerr;
  EXPECT_EQ(p->classes[0].create(&cerr), nullptr);
  EXPECT_NE(cerr.find(broken("throw_create")), std::string::npos) << cerr;
  EXPECT_NE(cerr.find("constructor refuses to run"), std::string::npos) << cerr;
}

TEST(Loader, UnknownPluginListsEveryPathTried) {
  PluginRegistry reg({"/nonexistent/a", TEST_PLUGIN_DIR});
  std::string err;
  EXPECT_EQ(reg.find("no_such_plugin", &err), nullptr);
  EXPECT_NE(err.find("/nonexistent/a/libtrailscope_no_such_plugin.so"), std::string::npos) << err;
  EXPECT_NE(err.find(std::string(TEST_PLUGIN_DIR) + "/libtrailscope_no_such_plugin.so"),
            std::string::npos)
      << err;
}

TEST(Loader, SearchOrderPutsCommandLineFirstThenEnvironmentThenGraph) {
  setenv("TRAILSCOPE_PLUGIN_PATH", "/env/one:/env/two", 1);
  const auto paths = standard_search_paths({"/cli"}, {"/graph"});
  unsetenv("TRAILSCOPE_PLUGIN_PATH");
  ASSERT_GE(paths.size(), 4u);
  EXPECT_EQ(paths[0], "/cli");
  EXPECT_EQ(paths[1], "/env/one");
  EXPECT_EQ(paths[2], "/env/two");
  EXPECT_EQ(paths[3], "/graph");
  EXPECT_NE(paths.back().find("lib/trailscope/plugins"), std::string::npos);
}

TEST(Loader, DiscoverReportsRefusedFilesWithoutStopping) {
  PluginRegistry reg({std::string(TEST_PLUGIN_DIR) + "/broken", TEST_PLUGIN_DIR});
  register_builtins(&reg);
  std::vector<std::string> errors;
  auto found = reg.discover(&errors);
  bool has_test_nodes = false, has_source = false;
  for (auto* p : found)
    has_test_nodes |= p->name == "test_nodes", has_source |= p->name == "source_video";
  EXPECT_TRUE(has_test_nodes);
  EXPECT_TRUE(has_source);
  // bad_abi, new_minor, bad_fingerprint, no_symbol, old_string_abi, undefined_symbol,
  // short_descriptor, short_node_class
  EXPECT_EQ(errors.size(), 8u);
}

}  // namespace
