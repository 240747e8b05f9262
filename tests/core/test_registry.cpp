#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "ocelot/error.hpp"
#include "ocelot/registry.hpp"
#include "test_support.hpp"

using namespace ocelot;
namespace fs = std::filesystem;

TEST(Registry, LoadsInTreePluginsFromTheDefaultDirectory) {
  PluginRegistry r;
  r.loadAll();
  EXPECT_TRUE(r.has(PluginKind::Transcription, "multiple_shooting"));
  EXPECT_TRUE(r.has(PluginKind::Cost, "quadratic"));
  const PluginClass& c = r.get(PluginKind::Cost, "quadratic");
  EXPECT_NE(c.library.find("libocelot_basic.so"), std::string::npos);
  EXPECT_FALSE(c.description.empty());
  EXPECT_FALSE(c.schema.params().empty());
}

TEST(Registry, SearchPathOrderConfigThenEnvironmentThenDefault) {
  setenv("OCELOT_PLUGIN_PATH", "/env/a:/env/b", 1);
  PluginRegistry r;
  r.setSearchPath({"/config/dir"});
  unsetenv("OCELOT_PLUGIN_PATH");
  const auto& p = r.searchPath();
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0], "/config/dir");
  EXPECT_EQ(p[1], "/env/a");
  EXPECT_EQ(p[2], "/env/b");
  EXPECT_EQ(p[3], PluginRegistry::defaultPluginDirectory());
  for (const auto& d : p) EXPECT_NE(d, ".") << "the current directory is never searched implicitly";
}

TEST(Registry, UnknownNameListsAvailableAndSuggestsClosest) {
  PluginRegistry r;
  r.loadAll();
  expectErrorContaining<PluginError>(
      [&] { r.get(PluginKind::Transcription, "multiple_shootin"); },
      {"unknown transcription plugin 'multiple_shootin'", "did you mean 'multiple_shooting'",
       "available transcription plugins: multiple_shooting"});
}

TEST(Registry, WrongKindForSlot) {
  PluginRegistry r;
  r.loadAll();
  expectErrorContaining<PluginError>(
      [&] { r.get(PluginKind::Solver, "quadratic"); },
      {"'quadratic' is a cost plugin", "cannot be used as a solver"});
}

TEST(Registry, LibraryThatFailsToLoadQuotesDlerror) {
  const fs::path dir = fs::temp_directory_path() / "ocelot_broken_plugins";
  fs::create_directories(dir);
  const fs::path so = dir / "libocelot_broken.so";
  std::ofstream(so) << std::string(512, 'x');  // long enough to be read as a header
  PluginRegistry r;
  r.setSearchPath({dir.string()});
  expectErrorContaining<PluginError>(
      [&] { r.loadAll(); }, {"cannot load plugin library", so.string(), "invalid ELF header"});
}

TEST(Registry, AbiMismatchIsRefused) {
  PluginRegistry r;
  const std::string so = std::string(OCELOT_TEST_PLUGIN_DIR) + "/bad_abi/libocelot_test_bad_abi.so";
  expectErrorContaining<PluginError>([&] { r.loadLibrary(so); },
                                     {so, "different ABI", "plugin ABI: ocelot-0.0.1",
                                      std::string("core ABI:   ") + PluginRegistry::coreAbiTag()});
}

TEST(Registry, TwoPluginsRegisteringTheSameName) {
  PluginRegistry r;
  const std::string a = std::string(OCELOT_TEST_PLUGIN_DIR) + "/dup_a/libocelot_test_dup_a.so";
  const std::string b = std::string(OCELOT_TEST_PLUGIN_DIR) + "/dup_b/libocelot_test_dup_b.so";
  r.loadLibrary(a);
  expectErrorContaining<PluginError>([&] { r.loadLibrary(b); },
                                     {"two plugins register the name 'duplicate_name'", a, b});
}

TEST(Registry, AbiTagNamesVersionCompilerAndEigen) {
  const std::string tag = PluginRegistry::coreAbiTag();
  EXPECT_NE(tag.find("ocelot-"), std::string::npos);
  EXPECT_NE(tag.find("gcc-"), std::string::npos);
  EXPECT_NE(tag.find("eigen-3.4"), std::string::npos);
  EXPECT_NE(tag.find("align"), std::string::npos);
}
