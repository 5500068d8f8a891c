#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gf/plugin.hpp"
#include "test_env.hpp"

using namespace gf;

namespace {
const std::string kBasic = std::string(GF_PLUGIN_DIR) + "/gf_basic.so";
std::string broken(const std::string& name) { return std::string(GF_BROKEN_DIR) + "/" + name + "/gf_" + name + ".so"; }
namespace fs = std::filesystem;
std::string canon(const std::string& p) { return fs::weakly_canonical(p).string(); }
// A fresh folder of its own for each test (ctest runs tests in parallel).
std::string scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("gf_lazy_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}
}  // namespace

TEST(Registry, DuplicateTypeNamesBothLibraries) {
  Registry r;
  NodeSpec s;
  s.type = "X";
  r.add(s, nullptr, "a.so");
  try {
    r.add(s, nullptr, "b.so");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "node type 'X' from b.so is already registered by a.so");
  }
}

TEST(Loader, LoadsBasicPluginWithExplicitTypes) {
  Registry r;
  PluginReport rep;
  ASSERT_EQ(load_plugin_file(r, kBasic, rep), "");
  ASSERT_EQ(rep.loaded.size(), 1u);
  EXPECT_EQ(rep.loaded[0].name, "basic");
  EXPECT_EQ(rep.loaded[0].types,
            (std::vector<std::string>{"SyntheticSource", "Identity", "Blend", "Threshold", "FrameCounter"}));
  ASSERT_NE(r.find("Identity"), nullptr);
  EXPECT_EQ(r.find("Identity")->library, kBasic);
  // Loading the same file again is a no-op, not a duplicate; the rest of the folder loads beside it.
  PluginReport again = load_plugins(r, {GF_PLUGIN_DIR});
  EXPECT_TRUE(again.errors.empty());
  for (auto& p : again.loaded) EXPECT_NE(p.path, kBasic);
}

TEST(Loader, ANewRegistryAtAFreedOnesAddressLoadsItsOwnTypes) {
  // Registries built one after another often land where the last one was freed; placement new makes it certain.
  alignas(Registry) unsigned char storage[sizeof(Registry)];
  auto* first = new (storage) Registry();
  PluginReport rep1;
  ASSERT_EQ(load_plugin_file(*first, kBasic, rep1), "");
  ASSERT_NE(first->find("SyntheticSource"), nullptr);
  first->~Registry();
  auto* second = new (storage) Registry();
  ASSERT_EQ(static_cast<void*>(second), static_cast<void*>(first));
  PluginReport rep2;
  ASSERT_EQ(load_plugin_file(*second, kBasic, rep2), "");
  EXPECT_EQ(rep2.loaded.size(), 1u) << "the file was taken as already loaded into the new registry";
  EXPECT_NE(second->find("SyntheticSource"), nullptr);
  second->~Registry();
}

TEST(Loader, ClearForgetsTheLoadedFilesSoTheyLoadAgain) {
  Registry r;
  PluginReport rep;
  ASSERT_EQ(load_plugin_file(r, kBasic, rep), "");
  r.clear();
  EXPECT_EQ(r.find("Identity"), nullptr);
  PluginReport again;
  ASSERT_EQ(load_plugin_file(r, kBasic, again), "");
  EXPECT_EQ(again.loaded.size(), 1u);
  EXPECT_NE(r.find("Identity"), nullptr);
}

TEST(Loader, RejectsWrongAbiVersion) {
  Registry r;
  PluginReport rep = load_plugins(r, {std::string(GF_BROKEN_DIR) + "/wrong_abi"});
  ASSERT_EQ(rep.errors.size(), 1u);
  EXPECT_EQ(rep.errors[0], "plugin " + broken("wrong_abi") +
                               " has ABI version 999 but this gestureflow expects ABI version 7; rebuild the plugin "
                               "against this core");
  EXPECT_TRUE(r.types().empty());
}

TEST(Loader, RejectsWrongBuildId) {
  Registry r;
  PluginReport rep = load_plugins(r, {std::string(GF_BROKEN_DIR) + "/wrong_build"});
  ASSERT_EQ(rep.errors.size(), 1u);
  EXPECT_EQ(rep.errors[0], "plugin " + broken("wrong_build") +
                               " cannot share C++ objects with this core (C++ standard library: plugin libc++, core "
                               "libstdc++; libstdc++ string ABI (_GLIBCXX_USE_CXX11_ABI): plugin 0, core 1; OpenCV "
                               "major.minor: plugin 3.2, core " GF_STR(CV_VERSION_MAJOR) "." GF_STR(CV_VERSION_MINOR) "): it was built as "
                               "'stdlib-libc++ cxx11abi-0 opencv-3.2.0 compiler-clang-7 core-0.0.1', core as '" +
                               core_build_id() + "'; rebuild the plugin against this core");
}

TEST(Loader, OnlyTheAbiDecidesNotTheCompiler) {
  // Another compiler (clang against a g++ core) and another core version: the same ABI, so no mismatch.
  const std::string core = core_build_id();
  std::string other = core;
  other.replace(other.find("compiler-"), std::string::npos, "compiler-clang-14 core-0.0.9");
  EXPECT_EQ(build_id_mismatch(other, core), "");
  EXPECT_EQ(build_id_mismatch(core, core), "");
  // An older build id without the stdlib word is refused, and says so.
  EXPECT_EQ(build_id_mismatch("gcc-12 cxx11abi-1 opencv-" GF_STR(CV_VERSION_MAJOR) "." GF_STR(CV_VERSION_MINOR) ".0 core-0.1.0", core),
            "C++ standard library: plugin (not recorded), core libstdc++");
  EXPECT_NE(std::string(core).find("stdlib-libstdc++ cxx11abi-1 opencv-"), std::string::npos) << core;
}

TEST(Loader, RejectsLibraryWithoutEntryPoint) {
  Registry r;
  PluginReport rep = load_plugins(r, {std::string(GF_BROKEN_DIR) + "/no_entry"});
  ASSERT_EQ(rep.errors.size(), 1u);
  EXPECT_EQ(rep.errors[0], "plugin " + broken("no_entry") +
                               " has no entry point 'gf_plugin_entry' (is it a gestureflow plugin?)");
}

TEST(Loader, RejectsDuplicateTypeAndRegistersNothingOfThatPlugin) {
  Registry r;
  PluginReport first;
  ASSERT_EQ(load_plugin_file(r, kBasic, first), "");
  PluginReport rep = load_plugins(r, {std::string(GF_BROKEN_DIR) + "/dup_type"});
  ASSERT_EQ(rep.errors.size(), 1u);
  EXPECT_EQ(rep.errors[0], "plugin " + broken("dup_type") + " registers node type 'Identity', which " + kBasic +
                               " already registers");
  EXPECT_EQ(r.find("TestUniqueFromDup"), nullptr);
  EXPECT_EQ(r.find("Identity")->library, kBasic);
}

TEST(Loader, RejectsFileThatIsNotALibrary) {
  Registry r;
  PluginReport rep = load_plugins(r, {std::string(GF_BROKEN_DIR) + "/not_a_library"});
  ASSERT_EQ(rep.errors.size(), 1u);
  const std::string path = std::string(GF_BROKEN_DIR) + "/not_a_library/gf_not_a_library.so";
  EXPECT_EQ(rep.errors[0].rfind("plugin " + path + " failed to load: ", 0), 0u) << rep.errors[0];
}

TEST(Loader, RegistrationExceptionDoesNotCrossTheEntryPoint) {
  Registry r;
  PluginReport rep = load_plugins(r, {std::string(GF_BROKEN_DIR) + "/throws"});
  ASSERT_EQ(rep.errors.size(), 1u);
  EXPECT_EQ(rep.errors[0], "plugin " + broken("throws") + " failed to register its node types: boom while registering");
}

TEST(Loader, MissingFolderIsSearchedButNotAnError) {
  Registry r;
  PluginReport rep = load_plugins(r, {"/nonexistent/gestureflow/plugins"});
  EXPECT_TRUE(rep.errors.empty());
  EXPECT_EQ(rep.searched, std::vector<std::string>{"/nonexistent/gestureflow/plugins"});
}

TEST(Loader, SearchPathPutsEnvironmentFirst) {
  setenv("GESTUREFLOW_PLUGIN_PATH", "/a:/b::/c", 1);
  auto dirs = default_plugin_dirs("/opt/gf/bin/gestureflow");
  unsetenv("GESTUREFLOW_PLUGIN_PATH");
  EXPECT_EQ(dirs, (std::vector<std::string>{"/a", "/b", "/c", "/opt/gf/lib/gestureflow/plugins"}));
}

// ---- Lazy loading through the plugin index ----------------------------------------------------------------------

TEST(LazyLoading, TheFirstRunIndexesEveryPluginTheNextLoadsOnlyTheTypesItLooksUp) {
  const std::string dir = scratch("first"), index = dir + "/index";
  Registry a;
  PluginReport r1 = load_plugins_lazily(a, {GF_PLUGIN_DIR}, index);
  EXPECT_TRUE(r1.errors.empty());
  ASSERT_GT(r1.loaded.size(), 3u);  // no index yet: everything loads, as load_plugins does
  EXPECT_TRUE(fs::exists(index));
  EXPECT_FALSE(a.has_resolver());

  Registry b;
  PluginReport r2 = load_plugins_lazily(b, {GF_PLUGIN_DIR}, index);
  EXPECT_TRUE(r2.errors.empty());
  EXPECT_TRUE(r2.loaded.empty()) << r2.loaded.front().path;
  EXPECT_EQ(r2.searched, r1.searched);
  EXPECT_FALSE(b.has_loaded(canon(kBasic)));
  ASSERT_NE(b.find("Identity"), nullptr);  // loads gf_basic.so, and only it
  EXPECT_EQ(b.find("Identity")->library, kBasic);
  EXPECT_TRUE(b.has_loaded(canon(kBasic)));
  for (const auto& p : r1.loaded) {
    if (p.path != kBasic) {
      EXPECT_FALSE(b.has_loaded(canon(p.path))) << p.path;
    }
  }
  EXPECT_NE(b.find("FrameCounter"), nullptr);  // the same file's other types need no more loading
  // Every type: the rest load, and then the registry holds what the eager one does.
  EXPECT_EQ(b.types(), a.types());
  EXPECT_FALSE(b.has_resolver());
  fs::remove_all(dir);
}

TEST(LazyLoading, ATypeNoIndexEntryNamesLoadsEveryPlugin) {
  const std::string dir = scratch("unknown"), index = dir + "/index";
  Registry a;
  load_plugins_lazily(a, {GF_PLUGIN_DIR}, index);
  Registry b;
  PluginReport r = load_plugins_lazily(b, {GF_PLUGIN_DIR}, index);
  ASSERT_TRUE(b.has_resolver());
  EXPECT_EQ(b.find("NoSuchNodeType"), nullptr);
  EXPECT_TRUE(b.has_loaded(canon(kBasic)));
  EXPECT_EQ(b.types(), a.types());  // so an "unknown node type" error can list and suggest every type
  EXPECT_FALSE(b.has_resolver());
  fs::remove_all(dir);
}

TEST(LazyLoading, AChangedPluginIsLoadedAndIndexedAgain) {
  const std::string dir = scratch("changed"), index = dir + "/index", plugins = dir + "/plugins";
  fs::create_directories(plugins);
  const std::string copy = plugins + "/gf_basic.so";
  fs::copy_file(kBasic, copy);
  Registry a, b, c, d;
  EXPECT_EQ(load_plugins_lazily(a, {plugins}, index).loaded.size(), 1u);
  EXPECT_EQ(load_plugins_lazily(b, {plugins}, index).loaded.size(), 0u);
  fs::last_write_time(copy, fs::last_write_time(copy) + std::chrono::hours(1));  // a rebuilt plugin
  PluginReport rc = load_plugins_lazily(c, {plugins}, index);
  ASSERT_EQ(rc.loaded.size(), 1u);
  EXPECT_EQ(rc.loaded[0].path, copy);
  EXPECT_NE(c.find("Identity"), nullptr);
  EXPECT_EQ(load_plugins_lazily(d, {plugins}, index).loaded.size(), 0u);  // indexed again
  EXPECT_NE(d.find("Identity"), nullptr);
  fs::remove_all(dir);
}

TEST(LazyLoading, ARejectedPluginIsReportedOnEveryRunWithTheSameError) {
  const std::string dir = scratch("rejected"), index = dir + "/index";
  const std::vector<std::string> dirs = {std::string(GF_BROKEN_DIR) + "/not_a_library", std::string(GF_BROKEN_DIR) + "/no_entry"};
  Registry eager;
  const PluginReport want = load_plugins(eager, dirs);
  ASSERT_EQ(want.errors.size(), 2u);
  for (int run = 0; run < 3; ++run) {
    Registry r;
    EXPECT_EQ(load_plugins_lazily(r, dirs, index).errors, want.errors) << "run " << run;
  }
  fs::remove_all(dir);
}

TEST(LazyLoading, TwoPluginsWithOneTypeAreReportedAsWithoutTheIndex) {
  const std::string dir = scratch("dup"), index = dir + "/index", plugins = dir + "/plugins";
  fs::create_directories(plugins);
  fs::copy_file(kBasic, plugins + "/gf_basic.so");
  const std::vector<std::string> dirs = {plugins, std::string(GF_BROKEN_DIR) + "/dup_type"};
  Registry eager;
  const PluginReport want = load_plugins(eager, dirs);
  ASSERT_EQ(want.errors.size(), 1u);
  for (int run = 0; run < 3; ++run) {  // no index, then the basic plugin indexed, then both
    Registry r;
    const PluginReport got = load_plugins_lazily(r, dirs, index);
    EXPECT_EQ(got.errors, want.errors) << "run " << run;
    EXPECT_EQ(r.types(), eager.types()) << "run " << run;
  }
  fs::remove_all(dir);
}

TEST(LazyLoading, ACorruptOrForeignIndexIsIgnoredAndRewritten) {
  const std::string dir = scratch("corrupt"), index = dir + "/index", plugins = dir + "/plugins";
  fs::create_directories(plugins);
  fs::copy_file(kBasic, plugins + "/gf_basic.so");
  for (const std::string& junk : {std::string("not an index\n"), std::string("gestureflow-plugin-index 1\n") + canon(plugins + "/gf_basic.so") + "\tx\ty\n",
                                  std::string("\0\1\2", 3)}) {
    {
      std::ofstream(index, std::ios::binary) << junk;
    }
    Registry a, b;
    EXPECT_EQ(load_plugins_lazily(a, {plugins}, index).loaded.size(), 1u);  // as if there were no index
    EXPECT_EQ(load_plugins_lazily(b, {plugins}, index).loaded.size(), 0u);  // rewritten
    EXPECT_NE(b.find("Identity"), nullptr);
  }
  fs::remove_all(dir);
}

TEST(LazyLoading, AnIndexWrittenForAnotherCoreIsIgnored) {
  const std::string dir = scratch("core"), index = dir + "/index", plugins = dir + "/plugins";
  fs::create_directories(plugins);
  fs::copy_file(kBasic, plugins + "/gf_basic.so");
  Registry a, b, c;
  EXPECT_EQ(load_plugins_lazily(a, {plugins}, index).loaded.size(), 1u);
  std::stringstream text;
  text << std::ifstream(index).rdbuf();
  std::string s = text.str();
  const std::size_t l2 = s.find('\n') + 1, l2_end = s.find('\n', l2);
  ASSERT_EQ(s.substr(l2, 5), "core\t");
  s.replace(l2, l2_end - l2, "core\t1\tanother build");  // the entries were checked by another core
  std::ofstream(index, std::ios::trunc) << s;
  EXPECT_EQ(load_plugins_lazily(b, {plugins}, index).loaded.size(), 1u);  // checked again by this one
  EXPECT_EQ(load_plugins_lazily(c, {plugins}, index).loaded.size(), 0u);
  fs::remove_all(dir);
}

TEST(LazyLoading, NoIndexPathMeansLoadEverything) {
  Registry a;
  PluginReport r = load_plugins_lazily(a, {GF_PLUGIN_DIR}, "");
  EXPECT_GT(r.loaded.size(), 3u);
  EXPECT_FALSE(a.has_resolver());
}
