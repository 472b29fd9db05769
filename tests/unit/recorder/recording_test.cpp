#include <gtest/gtest.h>
#include <jig/recorder/recording.h>
#include <jig/recorder/replayer.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace jig::recorder {
namespace {

namespace fs = std::filesystem;

std::string TempPath(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("jig-recording-test-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  fs::remove(p);
  fs::remove(p.string() + "-wal");
  fs::remove(p.string() + "-shm");
  return p.string();
}

RecordedSample Sample(std::int64_t t, const std::string& topic, std::size_t bytes) {
  RecordedSample s;
  s.time_ns = t;
  s.source_ns = 1700000000000000000 + t;
  s.topic = topic;
  s.type = "jig::idl::FixtureMsg";
  s.writer = "0102";
  for (std::size_t i = 0; i < bytes; ++i) s.cdr.push_back(static_cast<std::uint8_t>(i * 7));
  return s;
}

std::string ErrorOf(const std::string& path) {
  try {
    RecordingReader reader(path);
  } catch (const RecordingError& e) {
    return e.what();
  }
  return "(accepted)";
}

void Exec(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
      << sqlite3_errmsg(db);
  sqlite3_close(db);
}

TEST(RecordingTest, SamplesReadBackInOrderWithTheirBytes) {
  const std::string path = TempPath("roundtrip.db");
  {
    RecordingWriter out(path, 17);
    out.Add(Sample(1000, "jig/fixtures", 40));
    out.Add(Sample(2000, "jig/chat", 3));
    out.Commit();
    out.Add(Sample(5'000'000'000, "jig/fixtures", 100000));
    EXPECT_EQ(out.count(), 3);
  }
  RecordingReader in(path);
  EXPECT_EQ(in.summary().format_version, kFormatVersion);
  EXPECT_EQ(in.summary().domain, 17);
  EXPECT_EQ(in.summary().samples, 3);
  EXPECT_EQ(in.summary().duration_ns, 5'000'000'000);
  EXPECT_EQ(in.summary().topics.at("jig/fixtures"), 2);
  std::vector<RecordedSample> got;
  in.ForEach(INT64_MAX, [&](const RecordedSample& s) {
    got.push_back(s);
    return true;
  });
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[1].topic, "jig/chat");
  EXPECT_EQ(got[2].cdr, Sample(5'000'000'000, "jig/fixtures", 100000).cdr);
  EXPECT_EQ(got[0].source_ns, 1700000000000001000);
  std::size_t until_two_s = 0;
  in.ForEach(2'000'000'000, [&](const RecordedSample&) { return ++until_two_s > 0; });
  EXPECT_EQ(until_two_s, 2u);
}

TEST(RecordingTest, AnExistingFileIsNeverOverwritten) {
  const std::string path = TempPath("exists.db");
  std::ofstream(path) << "keep me";
  try {
    RecordingWriter out(path, 0);
    FAIL() << "accepted";
  } catch (const RecordingError& e) {
    EXPECT_EQ(std::string(e.what()), path + " exists (a recording is never overwritten)");
  }
  std::ifstream in(path);
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "keep me");
}

TEST(RecordingTest, AFileThatIsNotARecordingIsRefused) {
  const std::string text = TempPath("text.db");
  std::ofstream(text) << std::string(4096, 'x');
  EXPECT_EQ(ErrorOf(text), text + " is not a jig recording (not an SQLite database)");
  const std::string empty = TempPath("empty.db");
  std::ofstream{empty};
  EXPECT_EQ(ErrorOf(empty), empty + " is not a jig recording (not an SQLite database)");
  const std::string other = TempPath("other.db");
  Exec(other, "CREATE TABLE fixtures (name TEXT)");
  EXPECT_EQ(ErrorOf(other), other + " is not a jig recording (no recording metadata)");
  EXPECT_EQ(ErrorOf(TempPath("missing.db")),
            "cannot open " + TempPath("missing.db") + ": no such file or unreadable");
}

TEST(RecordingTest, ATruncatedRecordingIsRefused) {
  const std::string path = TempPath("truncated.db");
  {
    RecordingWriter out(path, 0);
    for (int i = 0; i < 50; ++i) out.Add(Sample(i * 1000, "jig/fixtures", 2000));
  }
  const auto size = fs::file_size(path);
  ASSERT_GT(size, 50u * 2000u);
  fs::resize_file(path, size / 2);
  EXPECT_EQ(ErrorOf(path), path + " is truncated (" + std::to_string(size / 2) + " of " +
                               std::to_string(size) + " bytes): the recording is incomplete");
}

TEST(RecordingTest, ARecordingOfANewerFormatIsRefused) {
  const std::string path = TempPath("newer.db");
  { RecordingWriter out(path, 0); }
  Exec(path, "UPDATE meta SET value = '2' WHERE key = 'format_version'");
  EXPECT_EQ(ErrorOf(path),
            path + " is a recording of format version 2; this jig reads version 1 and older");
}

TEST(RecordingTest, ReplayOptionsOutsideTheRecordingAreRefused) {
  RecordingSummary summary;
  summary.duration_ns = 12'340'000'000;
  ReplayOptions options;
  options.from_s = 5;
  options.to_s = 2;
  try {
    CheckReplayOptions(options, summary);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--to (2) must be after --from (5)");
  }
  options.from_s = 20;
  options.to_s = 30;
  try {
    CheckReplayOptions(options, summary);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--from 20 is after the end of the recording (12.3 s)");
  }
  options.from_s = 12;
  EXPECT_NO_THROW(CheckReplayOptions(options, summary));
}

}  // namespace
}  // namespace jig::recorder
