#include <gtest/gtest.h>

#include "gf/plugin.hpp"
#include "test_env.hpp"

using namespace gf;

namespace {
const std::string kBasic = std::string(GF_PLUGIN_DIR) + "/gf_basic.so";
std::string broken(const std::string& name) { return std::string(GF_BROKEN_DIR) + "/" + name + "/gf_" + name + ".so"; }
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
                               " has ABI version 999 but this gestureflow expects ABI version 6; rebuild the plugin "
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
