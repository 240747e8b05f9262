#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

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
  PluginRegistry r;
  const std::string so =
      std::string(OCELOT_TEST_PLUGIN_DIR) + "/undefined_symbol/libocelot_test_undefined_symbol.so";
  expectErrorContaining<PluginError>([&] { r.loadLibrary(so); },
                                     {"cannot load plugin library " + so,
                                      "undefined symbol: ocelot_test_symbol_that_nothing_defines",
                                      "a missing dependency of the plugin shows up here too"});
}

namespace {

const std::string kBadDescriptorDir = std::string(OCELOT_TEST_PLUGIN_DIR) + "/bad_descriptor";

std::string badDescriptor(const std::string& variant) {
  return kBadDescriptorDir + "/libocelot_test_" + variant + ".so";
}

// A fresh folder under the temporary directory, named after the running test.
fs::path scratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::temp_directory_path() / ("ocelot_registry_" + std::string(info->name()) +
                                                  "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A copy of a real plugin library (a test fixture) to damage.
fs::path copyOfFixture(const fs::path& dir, const std::string& name) {
  const fs::path so = dir / name;
  fs::copy_file(std::string(OCELOT_TEST_PLUGIN_DIR) + "/dup_a/libocelot_test_dup_a.so", so);
  return so;
}

}  // namespace

// Used to crash (SIGSEGV calling the null function).
TEST(Registry, DescriptorWithoutRegisterFunctionIsRefused) {
  PluginRegistry r;
  const std::string so = badDescriptor("null_register");
  expectErrorContaining<PluginError>(
      [&] { r.loadLibrary(so); }, {so, "invalid descriptor", "register_classes is a null pointer"});
}

TEST(Registry, DescriptorDefectsAreRefusedNamingTheLibrary) {
  PluginRegistry r;
  expectErrorContaining<PluginError>([&] { r.loadLibrary(badDescriptor("null_descriptor")); },
                                     {badDescriptor("null_descriptor"), "returned a null pointer"});
  expectErrorContaining<PluginError>([&] { r.loadLibrary(badDescriptor("null_abi_tag")); },
                                     {badDescriptor("null_abi_tag"), "ABI tag is a null pointer"});
  expectErrorContaining<PluginError>(
      [&] { r.loadLibrary(badDescriptor("bad_version")); },
      {badDescriptor("bad_version"), "descriptor version 7, this ocelot reads version 1"});
}

// A registration that throws half-way is a PluginError naming the library, and leaves no class.
TEST(Registry, RegistrationThatThrowsLeavesNothingBehind) {
  PluginRegistry r;
  const std::string so = badDescriptor("throwing_register");
  expectErrorContaining<PluginError>(
      [&] { r.loadLibrary(so); },
      {so, "failed while registering its classes", "the plugin's own registration error"});
  EXPECT_FALSE(r.has(PluginKind::Cost, "half_registered"));
}

// Used to crash (SIGBUS inside dlopen, which maps segments the file no longer holds).
TEST(Registry, TruncatedLibraryIsRefusedBeforeDlopen) {
  const fs::path dir = scratchDir();
  for (double fraction : {0.5, 0.9, 0.99}) {
    const fs::path so =
        copyOfFixture(dir, "libocelot_cut" + std::to_string(int(fraction * 100)) + ".so");
    const auto full = fs::file_size(so);
    fs::resize_file(so, static_cast<uintmax_t>(full * fraction));
    PluginRegistry r;
    expectErrorContaining<PluginError>(
        [&] { r.loadLibrary(so.string()); },
        {"cannot load plugin library " + so.string(), "it is truncated or damaged"});
  }
  const fs::path tiny = copyOfFixture(dir, "libocelot_tiny.so");
  fs::resize_file(tiny, 40);
  PluginRegistry r;
  expectErrorContaining<PluginError>(
      [&] { r.loadLibrary(tiny.string()); },
      {tiny.string(), "truncated: 40 bytes, shorter than an ELF header"});
  fs::remove_all(dir);
}

// Used to be reported as "No such file or directory".
TEST(Registry, LibraryForAnotherMachineSaysSo) {
  const fs::path dir = scratchDir();
  const fs::path so = copyOfFixture(dir, "libocelot_arm.so");
  {
    std::fstream f(so, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(18);
    const char aarch64[2] = {char(183), 0};  // EM_AARCH64, little-endian
    f.write(aarch64, 2);
  }
  PluginRegistry r;
  expectErrorContaining<PluginError>(
      [&] { r.loadLibrary(so.string()); },
      {so.string(), "built for another architecture (AArch64, 64-bit, little-endian)",
       "; this process is "});
  fs::remove_all(dir);
}

TEST(Registry, FileThatIsNotALibraryIsRefused) {
  const fs::path dir = scratchDir();
  const fs::path text = dir / "libocelot_x.so";
  std::ofstream(text) << "not a library\n";
  const fs::path folder = dir / "libocelot_folder.so";
  fs::create_directories(folder);
  const fs::path fifo = dir / "libocelot_fifo.so";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);  // dlopen would wait for a writer forever
  PluginRegistry r;
  expectErrorContaining<PluginError>([&] { r.loadLibrary(text.string()); },
                                     {text.string(), "not an ELF shared library"});
  expectErrorContaining<PluginError>([&] { r.loadLibrary(folder.string()); },
                                     {folder.string(), "not a regular file"});
  expectErrorContaining<PluginError>([&] { r.loadLibrary(fifo.string()); },
                                     {fifo.string(), "not a regular file"});
  expectErrorContaining<PluginError>([&] { r.loadLibrary((dir / "libocelot_none.so").string()); },
                                     {"libocelot_none.so", "No such file or directory"});
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// Loading on demand.

namespace {

struct CliResult {
  int code;
  std::string out, err;
};

CliResult runCli(const std::string& env, const std::string& args, const fs::path& scratch) {
  const std::string out = (scratch / "stdout").string(), err = (scratch / "stderr").string();
  const int status =
      std::system((env + " " + OCELOT_CLI + " " + args + " >" + out + " 2>" + err).c_str());
  auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  return {WEXITSTATUS(status), slurp(out), slurp(err)};
}

bool loadedFrom(PluginRegistry& r, const std::string& library_name) {
  for (const PluginClass* c : r.classes())
    if (fs::path(c->library).filename() == library_name) return true;
  return false;
}

}  // namespace

// A config's classes are found without loading every library: only the one that holds them.
TEST(Registry, LoadsOnlyTheLibraryOfTheClassUsed) {
  PluginRegistry r;
  const PluginClass& c = r.get(PluginKind::Cost, "quadratic");
  EXPECT_EQ(fs::path(c.library).filename(), "libocelot_basic.so");
  for (const PluginClass* loaded : r.classes())
    EXPECT_EQ(loaded->library, c.library) << loaded->name << " was loaded too";
  EXPECT_TRUE(r.has(PluginKind::Transcription, "multiple_shooting"));
  EXPECT_TRUE(loadedFrom(r, "libocelot_multiple_shooting.so"));
  EXPECT_FALSE(loadedFrom(r, "libocelot_ipopt.so"));
}

// Used to fail every command: one broken library anywhere on the search path stopped loadAll.
TEST(Registry, BrokenLibraryDoesNotStopAConfigThatDoesNotUseIt) {
  const fs::path dir = scratchDir();
  std::ofstream(dir / "libocelot_aaa_broken.so") << "not a library\n";
  copyOfFixture(dir, "libocelot_cut.so");
  fs::resize_file(dir / "libocelot_cut.so", 3000);
  PluginRegistry r;
  r.setSearchPath({dir.string()});
  EXPECT_NO_THROW(r.get(PluginKind::Transcription, "multiple_shooting"));
  // A name no library holds: the broken libraries are named, each with its problem.
  expectErrorContaining<PluginError>(
      [&] { r.get(PluginKind::Cost, "quadratc", "costs.0"); },
      {"costs.0: unknown cost plugin 'quadratc'", "did you mean 'quadratic'",
       "plugin libraries that cannot be loaded (one of them may hold it):",
       (dir / "libocelot_aaa_broken.so").string() + ": it is not an ELF shared library",
       (dir / "libocelot_cut.so").string() + ": it is truncated or damaged",
       "search path: " + dir.string() + ":"});

  const CliResult v = runCli("OCELOT_PLUGIN_PATH=" + dir.string(),
                             "validate " OCELOT_SOURCE_DIR "/examples/double_integrator.yaml", dir);
  EXPECT_EQ(v.code, 0) << v.out << v.err;
  // `ocelot plugins` lists every library that loads and reports the broken ones, exit 1.
  for (const char* format : {"", " --json", " --markdown"}) {
    const CliResult p =
        runCli("OCELOT_PLUGIN_PATH=" + dir.string(), std::string("plugins") + format, dir);
    EXPECT_EQ(p.code, 1) << format;
    EXPECT_NE(p.out.find("multiple_shooting"), std::string::npos) << format << p.out;
    EXPECT_NE(p.err.find("ocelot: error: cannot load plugin library " +
                         (dir / "libocelot_aaa_broken.so").string()),
              std::string::npos)
        << format << p.err;
    EXPECT_NE(p.err.find((dir / "libocelot_cut.so").string()), std::string::npos) << p.err;
  }
  fs::remove_all(dir);
}

// ocelot_add_plugin writes the index; the class is found from it, from any directory.
TEST(Registry, IndexWrittenAtBuildTimeListsTheClassesAndTheBuildId) {
  const std::string so = std::string(OCELOT_TEST_PLUGIN_DIR) + "/indexed/libocelot_test_indexed.so";
  std::ifstream in(PluginRegistry::indexPath(so));
  ASSERT_TRUE(in) << "no index next to " << so;
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), PluginRegistry::indexText(so));
  EXPECT_NE(text.str().find("\nlibrary libocelot_test_indexed.so\n"), std::string::npos);
  EXPECT_TRUE(std::regex_search(text.str(), std::regex("\nbuild-id [0-9a-f]{16,}\n")));
  EXPECT_NE(text.str().find("\nclass cost indexed_cost\n"), std::string::npos);
  PluginRegistry r;
  r.setSearchPath({fs::path(so).parent_path().string()});
  EXPECT_EQ(r.get(PluginKind::Cost, "indexed_cost").library, so);
  // The in-tree plugins have theirs too.
  EXPECT_TRUE(fs::exists(PluginRegistry::defaultPluginDirectory() + "/libocelot_basic.so.index"));
}

// Libraries without an index, or with one that is not theirs (another build id), are loaded one
// by one until the name is found; broken ones on the way are skipped.
TEST(Registry, UnindexedOrStaleIndexedLibrariesAreScanned) {
  const fs::path dir = scratchDir();
  std::ofstream(dir / "libocelot_aaa_broken.so") << "not a library\n";
  copyOfFixture(dir, "libocelot_dup.so");
  const std::string indexed =
      std::string(OCELOT_TEST_PLUGIN_DIR) + "/indexed/libocelot_test_indexed.so";
  fs::copy_file(indexed, dir / "libocelot_stale.so");
  std::string index;
  {
    std::ifstream in(PluginRegistry::indexPath(indexed));
    std::stringstream ss;
    ss << in.rdbuf();
    index = std::regex_replace(ss.str(), std::regex("libocelot_test_indexed"), "libocelot_stale");
  }
  std::ofstream(PluginRegistry::indexPath((dir / "libocelot_stale.so").string()))
      << std::regex_replace(index, std::regex("build-id [0-9a-f]+"), "build-id 00ff")
      << "class cost listed_but_absent\n";
  PluginRegistry r;
  r.setSearchPath({dir.string()});
  EXPECT_EQ(r.get(PluginKind::Cost, "duplicate_name").library, (dir / "libocelot_dup.so").string());
  EXPECT_EQ(r.get(PluginKind::Cost, "indexed_cost").library, (dir / "libocelot_stale.so").string());
  EXPECT_FALSE(r.has(PluginKind::Cost, "listed_but_absent"));
  fs::remove_all(dir);
}

// An index naming the class, for a library that does not load: the error says both.
TEST(Registry, IndexedLibraryThatFailsToLoadIsNamedWithItsError) {
  const fs::path dir = scratchDir();
  const fs::path so = dir / "libocelot_indexed.so";
  fs::copy_file(std::string(OCELOT_TEST_PLUGIN_DIR) + "/indexed/libocelot_test_indexed.so", so);
  std::ofstream(PluginRegistry::indexPath(so.string())) << PluginRegistry::indexText(so.string());
  // Damage the library past its headers: the build id still reads, dlopen's check fails.
  fs::resize_file(so, fs::file_size(so) - 100);
  PluginRegistry r;
  r.setSearchPath({dir.string()});
  expectErrorContaining<PluginError>(
      [&] { r.get(PluginKind::Cost, "indexed_cost", "costs.1"); },
      {"costs.1: plugin 'indexed_cost' is in " + so.string() + " (its index says so)",
       "cannot load plugin library " + so.string() + ": it is truncated or damaged"});
  fs::remove_all(dir);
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
