#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace jig::recorder {

/** The format version this build writes, and the newest it reads. */
inline constexpr int kFormatVersion = 1;

/** One recorded DDS sample. */
struct RecordedSample {
  /** Nanoseconds since the recording started (when it arrived at the recorder). */
  std::int64_t time_ns = 0;
  /** The writer's source timestamp, nanoseconds since the Unix epoch. */
  std::int64_t source_ns = 0;
  std::string topic;
  std::string type;
  /** The writer's GUID (hex). */
  std::string writer;
  /** The sample as serialised on the wire (CDR with its encapsulation header). */
  std::vector<std::uint8_t> cdr;
};

/** A file that cannot be read as a recording: not one, truncated, damaged, or of a
 * newer format version. The message names the file and the reason. */
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/** Writes a recording: an SQLite database with a `meta` table (key, value; `format_version`,
 * `created_utc`, `start_unix_ns`, `domain`) and a `samples` table, one row per sample in the
 * order of arrival. Rows are committed in batches (Commit()); WAL mode, so a process killed at
 * any moment leaves a readable file with every committed row. */
class RecordingWriter {
 public:
  /** Creates `path` for domain `domain`.
   * @throws RecordingError "PATH exists (a recording is never overwritten)" when it exists,
   *         or naming SQLite's reason when it cannot be created. */
  RecordingWriter(const std::string& path, int domain);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  /** Adds a row (in the open transaction). @throws RecordingError. */
  void Add(const RecordedSample& sample);
  /** Commits the rows added since the last commit. @throws RecordingError. */
  void Commit();

  std::int64_t count() const { return count_; }
  const std::string& path() const { return path_; }
  /** The steady-clock instant of `start_unix_ns`: samples' time_ns count from it. */
  std::chrono::steady_clock::time_point start() const { return start_; }
  /** When the recording started, ns since the Unix epoch (its `start_unix_ns`). */
  std::int64_t start_unix_ns() const { return start_unix_ns_; }

 private:
  void Exec(const std::string& sql, const std::string& what);
  std::string path_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;
  bool in_transaction_ = false;
  std::int64_t count_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::int64_t start_unix_ns_ = 0;
};

/** What a recording holds. */
struct RecordingSummary {
  int format_version = 0;
  std::string created_utc;
  int domain = -1;
  /** When the recording started, ns since the Unix epoch (0 when the file does not say). */
  std::int64_t start_unix_ns = 0;
  std::int64_t samples = 0;
  /** Time of the last sample, ns since the start. */
  std::int64_t duration_ns = 0;
  /** Samples per topic. */
  std::map<std::string, std::int64_t> topics;
};

/** Reads a recording, checking it first.
 * Opening refuses, with RecordingError:
 *  - "PATH is not a jig recording (REASON)": not SQLite, or no recording metadata;
 *  - "PATH is truncated (N of M bytes): the recording is incomplete";
 *  - "PATH is damaged (SQLite: REASON)";
 *  - "PATH is a recording of format version V; this jig reads version 1 and older". */
class RecordingReader {
 public:
  /** @throws RecordingError as above, or "cannot open PATH: REASON". */
  explicit RecordingReader(const std::string& path);
  ~RecordingReader();
  RecordingReader(const RecordingReader&) = delete;
  RecordingReader& operator=(const RecordingReader&) = delete;

  const RecordingSummary& summary() const { return summary_; }

  /** Hands every sample with time_ns <= `to_ns` to `visit`, in recorded order, until `visit`
   * returns false. @throws RecordingError when a row cannot be read. */
  void ForEach(std::int64_t to_ns, const std::function<bool(const RecordedSample&)>& visit) const;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
  RecordingSummary summary_;
};

}  // namespace jig::recorder
