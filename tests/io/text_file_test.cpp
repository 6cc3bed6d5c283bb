// Checked output files (util/text_file.h): a full disk is an error, not a silent success, and
// strings that are not UTF-8 are written instead of failing the run at its end.
#include "reconplan/util/text_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "reconplan/util/error.h"
#include "temp_dir.h"

namespace reconplan {
namespace {

TEST(TextFile, FullDiskIsAnErrorNamingTheFile) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  // /dev/full accepts the open and fails every write with ENOSPC, as a full disk does; a small
  // file is only written at close, which an unchecked ofstream never looks at.
  try {
    write_text_file("/dev/full", "x,y,z\n1,2,3\n");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full: write failed (No space left on device"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(write_json_file("/dev/full", nlohmann::json{{"a", 1}}), Error);
}

TEST(TextFile, MissingDirectoryIsAnError) {
  const test::TempDir dir;
  EXPECT_THROW(write_text_file(dir / "no/such/dir.txt", "x"), Error);
}

TEST(TextFile, NonUtf8StringsAreWrittenWithReplacementCharacters) {
  const test::TempDir dir;
  // A Latin-1 file name ("Zürich.yaml" with ü = 0xFC): nlohmann::json::dump() throws type_error 316.
  const nlohmann::json summary = {{"config", "/data/Z\xfcrich.yaml"}};
  EXPECT_THROW((void)summary.dump(), nlohmann::json::type_error);
  write_json_file(dir / "summary.json", summary);
  std::ifstream in(dir / "summary.json");
  const nlohmann::json read = nlohmann::json::parse(in);  // valid UTF-8 JSON
  EXPECT_EQ(read["config"].get<std::string>(), "/data/Z\xef\xbf\xbdrich.yaml");
}

}  // namespace
}  // namespace reconplan
