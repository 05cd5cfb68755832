#include "hexembed/core/atomic_file.hpp"
#include "hexembed/core/errors.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

namespace fs = std::filesystem;
using namespace hexembed;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t files_in(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

}  // namespace

TEST(AtomicFile, CommitRenamesIntoPlaceAndLeavesNoTemporary) {
  const fs::path dir = test::temp_dir("atomic_commit");
  const fs::path target = dir / "out.txt";
  {
    AtomicFile f(target);
    f.stream() << "hello";
    EXPECT_FALSE(fs::exists(target)) << "the target must not appear before commit";
    EXPECT_EQ(f.temp_path().parent_path(), dir) << "the temporary lives in the target folder (same file system)";
    f.commit();
  }
  EXPECT_EQ(slurp(target), "hello");
  EXPECT_EQ(files_in(dir), 1u);
}

TEST(AtomicFile, WithoutCommitNothingIsLeftAndAnOldFileSurvives) {
  const fs::path dir = test::temp_dir("atomic_abort");
  const fs::path target = dir / "out.txt";
  { std::ofstream(target) << "old"; }
  try {
    AtomicFile f(target);
    f.stream() << "partial new content";
    throw std::runtime_error("a failure half way");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(slurp(target), "old");
  EXPECT_EQ(files_in(dir), 1u);
}

TEST(AtomicFile, MissingFolderIsAnIOErrorNamingTheFile) {
  const fs::path dir = test::temp_dir("atomic_missing");
  try {
    AtomicFile f(dir / "no" / "such" / "out.msh");
    FAIL() << "expected IOError";
  } catch (const IOError& e) {
    EXPECT_NE(std::string(e.what()).find("out.msh"), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, WritersThatOpenByNameUseTheTemporaryPath) {
  const fs::path dir = test::temp_dir("atomic_by_name");
  const fs::path target = dir / "x.bin";
  AtomicFile f(target);
  f.close_stream();
  { std::ofstream(f.temp_path(), std::ios::binary) << "abc"; }
  f.commit();
  EXPECT_EQ(slurp(target), "abc");
}
