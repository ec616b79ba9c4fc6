// io::writeFileAtomically (issue #19, defects 11-13): whole files, written through symlinks,
// non-regular files refused, and no temporary left behind by SIGINT/SIGTERM during a write.
#include "multiarm/io/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "multiarm/core/error.hpp"

namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("multiarm_atomic_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

bool hasTemporary(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
  }
  return false;
}

TEST(AtomicFile, WritesThroughASymlinkAndKeepsIt) {
  const fs::path dir = freshDir("symlink");
  fs::create_symlink("real.txt", dir / "link.txt");
  multiarm::io::writeFileAtomically((dir / "link.txt").string(), "hello");
  EXPECT_TRUE(fs::is_symlink(dir / "link.txt"));
  EXPECT_EQ(multiarm::io::readFile((dir / "real.txt").string()), "hello");
  EXPECT_EQ(multiarm::io::outputTarget((dir / "link.txt").string()), (dir / "real.txt").string());
}

TEST(AtomicFile, RefusesNonRegularFiles) {
  const fs::path dir = freshDir("nonregular");
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0644), 0);
  EXPECT_THROW(multiarm::io::writeFileAtomically((dir / "fifo").string(), "x"), multiarm::Error);
  EXPECT_TRUE(fs::is_fifo(dir / "fifo"));
  EXPECT_THROW(multiarm::io::writeFileAtomically(dir.string(), "x"), multiarm::Error);
  EXPECT_THROW(multiarm::io::checkOutputPath("/dev/null", "--out"), multiarm::Error);
  EXPECT_THROW(multiarm::io::checkOutputPath("", "--out"), multiarm::Error);
  EXPECT_THROW(multiarm::io::checkOutputPath((dir / "missing" / "x").string(), "--out"), multiarm::Error);
  EXPECT_NO_THROW(multiarm::io::checkOutputPath((dir / "new.txt").string(), "--out"));
  EXPECT_FALSE(fs::exists(dir / "new.txt"));
  EXPECT_FALSE(hasTemporary(dir));
}

TEST(AtomicFile, StreamingWriterThatThrowsLeavesNothing) {
  const fs::path dir = freshDir("throws");
  multiarm::io::writeFileAtomically((dir / "a.txt").string(), "old");
  EXPECT_THROW(multiarm::io::writeFileAtomically((dir / "a.txt").string(),
                                                 [](std::ostream& out) {
                                                   out << "half";
                                                   throw multiarm::Error("stop");
                                                 }),
               multiarm::Error);
  EXPECT_EQ(multiarm::io::readFile((dir / "a.txt").string()), "old");
  EXPECT_FALSE(hasTemporary(dir));
}

// A signal in the middle of a write: the process dies of it, the temporary is gone and the old
// file is intact.
void dieDuringWrite(const fs::path& file, int signal) {
  multiarm::io::writeFileAtomically(file.string(), [signal](std::ostream& out) {
    out << std::string(1 << 20, 'x') << std::flush;
    std::raise(signal);
  });
}

TEST(AtomicFileDeathTest, SigtermOrSigintDuringAWriteRemovesTheTemporary) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  for (const int signal : {SIGTERM, SIGINT}) {
    const fs::path dir = freshDir("signal" + std::to_string(signal));
    multiarm::io::writeFileAtomically((dir / "plan.json").string(), "old");
    EXPECT_EXIT(dieDuringWrite(dir / "plan.json", signal), ::testing::KilledBySignal(signal), "");
    EXPECT_FALSE(hasTemporary(dir));
    EXPECT_EQ(multiarm::io::readFile((dir / "plan.json").string()), "old");
  }
}

}  // namespace
