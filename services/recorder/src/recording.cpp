#include <fmt/format.h>
#include <jig/recorder/recording.h>
#include <sqlite3.h>
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <ctime>
#include <fstream>

namespace jig::recorder {
namespace {

constexpr const char* kSchema =
    "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);"
    "CREATE TABLE samples (id INTEGER PRIMARY KEY, time_ns INTEGER NOT NULL, "
    "source_ns INTEGER NOT NULL, topic TEXT NOT NULL, type TEXT NOT NULL, "
    "writer TEXT NOT NULL, cdr BLOB NOT NULL);";

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  std::array<char, 32> text{};
  std::strftime(text.data(), text.size(), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text.data();
}

std::uint32_t BigEndian(const unsigned char* p, int bytes) {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

// SQLite reads a short file as if the missing pages were never written; the
// header's page count (valid when its change counter matches) says how long it must be.
void CheckHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RecordingError(fmt::format("cannot open {}: no such file or unreadable", path));
  std::array<unsigned char, 100> header{};
  in.read(reinterpret_cast<char*>(header.data()), header.size());
  const auto got = in.gcount();
  static const std::string kMagic("SQLite format 3", 16);
  if (got < 100 || std::string(reinterpret_cast<char*>(header.data()), 16) != kMagic) {
    throw RecordingError(fmt::format("{} is not a jig recording (not an SQLite database)", path));
  }
  std::uint32_t page_size = BigEndian(&header[16], 2);
  if (page_size == 1) page_size = 65536;
  const std::uint32_t pages = BigEndian(&header[28], 4);
  const bool count_valid = BigEndian(&header[24], 4) == BigEndian(&header[92], 4);
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) {
    throw RecordingError(fmt::format("cannot open {}: cannot read its size", path));
  }
  const auto expected = static_cast<std::int64_t>(pages) * page_size;
  if (count_valid && pages > 0 && st.st_size < expected) {
    throw RecordingError(
        fmt::format("{} is truncated ({} of {} bytes): the recording is incomplete", path,
                    st.st_size, expected));
  }
}

}  // namespace

RecordingWriter::RecordingWriter(const std::string& path, int domain) : path_(path) {
  struct stat st {};
  if (stat(path.c_str(), &st) == 0) {
    throw RecordingError(fmt::format("{} exists (a recording is never overwritten)", path));
  }
  int rc = sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  if (rc != SQLITE_OK) {
    std::string reason = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw RecordingError(fmt::format("cannot create recording {}: {}", path, reason));
  }
  try {
    Exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;", "setting WAL mode");
    Exec(std::string("BEGIN;") + kSchema, "creating the tables");
    // One instant on both clocks: samples are timed on the steady one, from here.
    start_ = std::chrono::steady_clock::now();
    const auto start = std::chrono::duration_cast<std::chrono::nanoseconds>(
                           std::chrono::system_clock::now().time_since_epoch())
                           .count();
    start_unix_ns_ = start;
    Exec(fmt::format("INSERT INTO meta VALUES ('format_version', '{}'), ('created_utc', '{}'), "
                     "('start_unix_ns', '{}'), ('domain', '{}'); COMMIT;",
                     kFormatVersion, UtcNow(), start, domain),
         "writing the metadata");
    rc = sqlite3_prepare_v2(db_,
                            "INSERT INTO samples (time_ns, source_ns, topic, type, writer, cdr) "
                            "VALUES (?, ?, ?, ?, ?, ?)",
                            -1, &insert_, nullptr);
    if (rc != SQLITE_OK) throw RecordingError("preparing: " + std::string(sqlite3_errmsg(db_)));
  } catch (...) {
    sqlite3_finalize(insert_);
    sqlite3_close(db_);
    throw;
  }
}

RecordingWriter::~RecordingWriter() {
  try {
    Commit();
  } catch (...) {
    // A destructor cannot report; Commit() before destruction to see errors.
  }
  sqlite3_finalize(insert_);
  sqlite3_close(db_);
}

void RecordingWriter::Exec(const std::string& sql, const std::string& what) {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string reason = error ? error : sqlite3_errmsg(db_);
    sqlite3_free(error);
    throw RecordingError(fmt::format("recording {}: {}: {}", path_, what, reason));
  }
}

void RecordingWriter::Add(const RecordedSample& s) {
  if (!in_transaction_) {
    Exec("BEGIN", "starting a transaction");
    in_transaction_ = true;
  }
  sqlite3_reset(insert_);
  sqlite3_bind_int64(insert_, 1, s.time_ns);
  sqlite3_bind_int64(insert_, 2, s.source_ns);
  sqlite3_bind_text(insert_, 3, s.topic.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(insert_, 4, s.type.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(insert_, 5, s.writer.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_blob(insert_, 6, s.cdr.data(), static_cast<int>(s.cdr.size()), SQLITE_TRANSIENT);
  if (sqlite3_step(insert_) != SQLITE_DONE) {
    throw RecordingError(
        fmt::format("recording {}: writing a {} sample: {}", path_, s.topic, sqlite3_errmsg(db_)));
  }
  ++count_;
}

void RecordingWriter::Commit() {
  if (!in_transaction_) return;
  in_transaction_ = false;
  Exec("COMMIT", "committing");
}

RecordingReader::RecordingReader(const std::string& path) : path_(path) {
  CheckHeader(path);
  int rc = sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr);
  if (rc != SQLITE_OK) {
    std::string reason = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw RecordingError(fmt::format("cannot open {}: {}", path, reason));
  }
  auto fail = [this](const std::string& message) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw RecordingError(message);
  };
  auto damaged = [&]() {
    fail(fmt::format("{} is damaged (SQLite: {})", path_, sqlite3_errmsg(db_)));
  };
  sqlite3_stmt* stmt = nullptr;
  rc = sqlite3_prepare_v2(db_, "SELECT key, value FROM meta", -1, &stmt, nullptr);
  if (rc == SQLITE_NOTADB)
    fail(fmt::format("{} is not a jig recording (not an SQLite database)", path));
  if (rc == SQLITE_CORRUPT) damaged();
  if (rc != SQLITE_OK) fail(fmt::format("{} is not a jig recording (no recording metadata)", path));
  std::map<std::string, std::string> meta;
  while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) {
    const auto* k = sqlite3_column_text(stmt, 0);
    const auto* v = sqlite3_column_text(stmt, 1);
    if (k && v) meta[reinterpret_cast<const char*>(k)] = reinterpret_cast<const char*>(v);
  }
  sqlite3_finalize(stmt);
  if (rc != SQLITE_DONE) damaged();
  auto version = meta.find("format_version");
  if (version == meta.end()) {
    fail(fmt::format("{} is not a jig recording (no format version in its metadata)", path));
  }
  try {
    summary_.format_version = std::stoi(version->second);
  } catch (const std::exception&) {
    fail(fmt::format("{} is not a jig recording (format version '{}')", path, version->second));
  }
  if (summary_.format_version > kFormatVersion) {
    fail(fmt::format("{} is a recording of format version {}; this jig reads version {} and older",
                     path, summary_.format_version, kFormatVersion));
  }
  summary_.created_utc = meta["created_utc"];
  try {
    summary_.domain = std::stoi(meta["domain"]);
  } catch (const std::exception&) {
    summary_.domain = -1;
  }
  try {
    summary_.start_unix_ns = std::stoll(meta["start_unix_ns"]);
  } catch (const std::exception&) {
    summary_.start_unix_ns = 0;
  }
  // Every page is read once here, so a damaged file is refused before anything is replayed.
  rc = sqlite3_prepare_v2(db_, "PRAGMA quick_check", -1, &stmt, nullptr);
  if (rc != SQLITE_OK) damaged();
  std::string check;
  if (sqlite3_step(stmt) == SQLITE_ROW) {
    const auto* text = sqlite3_column_text(stmt, 0);
    check = text ? reinterpret_cast<const char*>(text) : "";
  } else {
    check = sqlite3_errmsg(db_);
  }
  sqlite3_finalize(stmt);
  if (check != "ok") fail(fmt::format("{} is damaged (SQLite: {})", path, check));
  rc = sqlite3_prepare_v2(db_, "SELECT topic, COUNT(*), MAX(time_ns) FROM samples GROUP BY topic",
                          -1, &stmt, nullptr);
  if (rc != SQLITE_OK) fail(fmt::format("{} is not a jig recording (no samples table)", path));
  while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) {
    const std::string topic = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
    const std::int64_t n = sqlite3_column_int64(stmt, 1);
    summary_.topics[topic] = n;
    summary_.samples += n;
    summary_.duration_ns =
        std::max<std::int64_t>(summary_.duration_ns, sqlite3_column_int64(stmt, 2));
  }
  sqlite3_finalize(stmt);
  if (rc != SQLITE_DONE) damaged();
}

RecordingReader::~RecordingReader() { sqlite3_close(db_); }

void RecordingReader::ForEach(std::int64_t to_ns,
                              const std::function<bool(const RecordedSample&)>& visit) const {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_,
                         "SELECT time_ns, source_ns, topic, type, writer, cdr FROM samples "
                         "WHERE time_ns <= ? ORDER BY id",
                         -1, &stmt, nullptr) != SQLITE_OK) {
    throw RecordingError(fmt::format("{}: reading the samples: {}", path_, sqlite3_errmsg(db_)));
  }
  sqlite3_bind_int64(stmt, 1, to_ns);
  RecordedSample s;
  int rc;
  while ((rc = sqlite3_step(stmt)) == SQLITE_ROW) {
    s.time_ns = sqlite3_column_int64(stmt, 0);
    s.source_ns = sqlite3_column_int64(stmt, 1);
    s.topic = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 2));
    s.type = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 3));
    s.writer = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 4));
    const auto* blob = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt, 5));
    s.cdr.assign(blob, blob + sqlite3_column_bytes(stmt, 5));
    if (!visit(s)) break;
  }
  const std::string reason = rc == SQLITE_ROW || rc == SQLITE_DONE ? "" : sqlite3_errmsg(db_);
  sqlite3_finalize(stmt);
  if (!reason.empty()) {
    throw RecordingError(fmt::format("{}: reading the samples: {}", path_, reason));
  }
}

}  // namespace jig::recorder
