// Writing outputs (core/atomic_file.hpp): whole files renamed into place, a
// symbolic link written through (the link kept), and outputs that a rename
// would swap out — directories, FIFOs, devices — refused in one line with
// the path, before anything is written.
#include "core/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>

#include "core/error.hpp"

namespace fs = std::filesystem;

namespace {

std::string scratch(const std::string& name) {
  const fs::path dir = fs::path(BODYTWIN_TEST_TMP) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

/// The InputError message of write_file_atomic(path, ...), "" if none.
std::string refusal(const std::string& path) {
  try {
    bodytwin::write_file_atomic(path, "new\n");
  } catch (const bodytwin::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(AtomicFile, ReplacesARegularFileWholeAndLeavesNoTemporary) {
  const std::string dir = scratch("atomic_regular");
  bodytwin::write_file_atomic(dir + "/out.txt", "old\n");
  bodytwin::write_file_atomic(dir + "/out.txt", "new\n");
  EXPECT_EQ(bodytwin::read_file(dir + "/out.txt"), "new\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(AtomicFile, WritesThroughASymbolicLinkAndKeepsTheLink) {
  const std::string dir = scratch("atomic_link");
  bodytwin::write_file_atomic(dir + "/real.txt", "old\n");
  fs::create_symlink("real.txt", dir + "/link.txt");  // relative, as `ln -s` makes it
  fs::create_symlink(dir + "/link.txt", dir + "/chain.txt");
  bodytwin::write_file_atomic(dir + "/chain.txt", "new\n");
  EXPECT_TRUE(fs::is_symlink(dir + "/chain.txt"));
  EXPECT_TRUE(fs::is_symlink(dir + "/link.txt"));
  EXPECT_EQ(bodytwin::read_file(dir + "/real.txt"), "new\n");
  // A dangling link creates its target.
  fs::create_symlink("later.txt", dir + "/dangling.txt");
  bodytwin::write_file_atomic(dir + "/dangling.txt", "made\n");
  EXPECT_EQ(bodytwin::read_file(dir + "/later.txt"), "made\n");
  fs::create_symlink("loop_b", dir + "/loop_a");
  fs::create_symlink("loop_a", dir + "/loop_b");
  EXPECT_NE(refusal(dir + "/loop_a").find("symbolic links loop"), std::string::npos);
}

TEST(AtomicFile, RefusesFifosDirectoriesAndDevicesBeforeWriting) {
  const std::string dir = scratch("atomic_special");
  ASSERT_EQ(::mkfifo((dir + "/fifo").c_str(), 0600), 0);
  EXPECT_EQ(refusal(dir + "/fifo"), dir +
                                        "/fifo: the output is a FIFO, which bodytwin does not replace; give a "
                                        "regular file path (outputs are written whole, then renamed into place)");
  EXPECT_TRUE(fs::is_fifo(dir + "/fifo"));
  fs::create_directories(dir + "/sub");
  EXPECT_NE(refusal(dir + "/sub").find(": the output is a directory"), std::string::npos);
  fs::create_symlink(dir + "/fifo", dir + "/to_fifo");
  EXPECT_NE(refusal(dir + "/to_fifo").find(": the output is a FIFO"), std::string::npos);
  EXPECT_NE(refusal("/dev/null").find("/dev/null: the output is a device"), std::string::npos);
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 3);  // no temporary left
}
