#include "facies/core/file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/test_meshes.h"

namespace facies {
namespace {

using test::ErrorOf;
using ::testing::HasSubstr;

TEST(FileTest, WritesAtomicallyAndReplaces) {
  test::TempDir dir;
  WriteFileAtomically(dir / "a.txt", "first");
  WriteFileAtomically(dir / "a.txt", "second");
  EXPECT_EQ(ReadFileToString(dir / "a.txt"), "second");
  EXPECT_EQ(dir.CountEntries(), 1);  // no temporary left
}

TEST(FileTest, RefusesDirectoriesAndMissingFolders) {
  test::TempDir dir;
  std::filesystem::create_directory(dir / "sub");
  EXPECT_THAT(ErrorOf([&] { WriteFileAtomically(dir / "sub", "x"); }), HasSubstr("is a directory"));
  EXPECT_EQ(ErrorOf([&] { WriteFileAtomically(dir / "no/a.txt", "x"); }),
            "cannot write '" + (dir / "no/a.txt").string() + "': the folder '" +
                (dir / "no").string() + "' does not exist");
  EXPECT_EQ(dir.CountEntries(), 1);
}

TEST(FileTest, ReadErrorsNameThePath) {
  test::TempDir dir;
  EXPECT_EQ(ErrorOf([&] { ReadFileToString(dir / "none"); }),
            (dir / "none").string() + ": no such file");
  EXPECT_THAT(ErrorOf([&] { ReadFileToString(dir.path()); }), HasSubstr("is a directory"));
}

}  // namespace
}  // namespace facies
