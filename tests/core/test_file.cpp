// readInputFile: regular files only, bounded size, errors that name the file.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "ocelot/error.hpp"
#include "ocelot/file.hpp"

namespace ocelot {
namespace {

namespace fs = std::filesystem;

std::string errorOf(const std::string& path, std::size_t limit = kMaxInputFileBytes) {
  try {
    readInputFile(path, "config file", limit);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("ocelot_file_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir / name;
}

TEST(ReadInputFile, ReadsARegularFile) {
  const fs::path p = scratch("a.yaml");
  std::ofstream(p) << "horizon: {intervals: 3}\n";
  EXPECT_EQ(readInputFile(p.string(), "config file"), "horizon: {intervals: 3}\n");
}

TEST(ReadInputFile, RefusesDevicesFifosAndDirectoriesWithoutReadingThem) {
  EXPECT_NE(errorOf("/dev/zero").find("'/dev/zero': is a character device"), std::string::npos)
      << errorOf("/dev/zero");
  const fs::path fifo = scratch("fifo");
  fs::remove(fifo);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(errorOf(fifo.string()).find("is a fifo"), std::string::npos);
  EXPECT_NE(errorOf(fifo.parent_path().string()).find("is a directory"), std::string::npos);
}

TEST(ReadInputFile, RefusesAMissingOrTooLargeFileNamingIt) {
  EXPECT_NE(
      errorOf("/nonexistent/x.yaml").find("config file '/nonexistent/x.yaml': does not exist"),
      std::string::npos);
  const fs::path p = scratch("big.yaml");
  std::ofstream(p) << std::string(100, 'x');
  const std::string e = errorOf(p.string(), 64);
  EXPECT_NE(e.find("100 bytes, more than the limit of 64"), std::string::npos) << e;
}

}  // namespace
}  // namespace ocelot
