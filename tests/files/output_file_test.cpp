#include "semiactive/files/output_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "../support/fresh_folder.hpp"
#include "../support/write_failure.hpp"

namespace semiactive::files {
namespace {

namespace fs = std::filesystem;

std::string error_of(const fs::path& file, const std::string& text = "data") {
  try {
    write_file_atomically(file, text);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Nothing named <file>.partial* is left beside the file.
bool no_temporary_left(const fs::path& folder) {
  for (const fs::directory_entry& e : fs::directory_iterator(folder))
    if (e.path().filename().string().find(".partial") != std::string::npos) return false;
  return true;
}

TEST(OutputFile, ReplacesARegularFileWhole) {
  const fs::path dir = testing::fresh_folder("output_file");
  write_file_atomically(dir / "a.json", "first");
  write_file_atomically(dir / "a.json", "second, longer");
  EXPECT_EQ(read(dir / "a.json"), "second, longer");
  EXPECT_TRUE(no_temporary_left(dir));
}

TEST(OutputFile, RefusesToReplaceADeviceAFifoAFolderOrALink) {
  const fs::path dir = testing::fresh_folder("output_file");
  // /dev/full: once turned into a regular file by rename (as root), now refused and left a device.
  const std::string full = error_of("/dev/full");
  EXPECT_NE(full.find("/dev/full: exists and is a device"), std::string::npos) << full;
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
  ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0600), 0);
  const std::string fifo = error_of(dir / "pipe");
  EXPECT_NE(fifo.find("is a FIFO"), std::string::npos) << fifo;
  EXPECT_TRUE(fs::is_fifo(dir / "pipe"));
  fs::create_directory(dir / "folder");
  EXPECT_NE(error_of(dir / "folder").find("is a directory"), std::string::npos);
  write_file_atomically(dir / "target", "kept");
  fs::create_symlink(dir / "target", dir / "link");
  EXPECT_NE(error_of(dir / "link").find("is a symbolic link"), std::string::npos);
  EXPECT_EQ(read(dir / "target"), "kept");
  EXPECT_TRUE(no_temporary_left(dir));
}

TEST(OutputFile, MakesNoMissingFolderAndSaysHow) {
  const fs::path dir = testing::fresh_folder("output_file");
  const std::string e = error_of(dir / "missing" / "deeper" / "a.json");
  EXPECT_NE(e.find("does not exist (create it first: mkdir -p " + (dir / "missing" / "deeper").string()),
            std::string::npos)
      << e;
  EXPECT_FALSE(fs::exists(dir / "missing"));
}

TEST(OutputFile, MakesTheNamedFolderOnlyWhenItsParentExists) {
  const fs::path dir = testing::fresh_folder("output_file");
  make_output_folder(dir / "run", "--out");
  EXPECT_TRUE(fs::is_directory(dir / "run"));
  make_output_folder(dir / "run", "--out");  // there already: nothing to do
  try {
    make_output_folder(dir / "a" / "b", "--out");
    ADD_FAILURE() << "a chain of folders was made";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--out: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mkdir -p"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "a"));
  write_file_atomically(dir / "file", "x");
  EXPECT_THROW(make_output_folder(dir / "file", "--out"), std::runtime_error);
}

TEST(OutputFile, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  const fs::path dir = testing::fresh_folder("output_file");
  write_file_atomically(dir / "a.json", "old");
  // A file size limit makes the write fail (EFBIG) as a full disk would.
  const std::string e = [&] {
    const testing::FileSizeLimit limit(8);
    return error_of(dir / "a.json", "new text longer than eight bytes");
  }();
  EXPECT_NE(e.find("write failed"), std::string::npos) << e;
  EXPECT_NE(e.find("nothing replaced"), std::string::npos) << e;
  EXPECT_EQ(read(dir / "a.json"), "old");
  EXPECT_TRUE(no_temporary_left(dir));
}

}  // namespace
}  // namespace semiactive::files
