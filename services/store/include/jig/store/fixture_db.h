#pragma once

#include <jig/core/fixture.h>

#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace jig::store {

/** A SQLite file holding the winning version (live or tombstone) of every fixture.
 * Rows hold the fixture's wire encoding (CDR), so a reload yields bit-identical versions.
 * Written in WAL mode: a process killed at any moment loses no committed row. */
class FixtureDb {
 public:
  /** Opens or creates `path`.
   * @throws std::runtime_error naming the file and SQLite's reason. */
  explicit FixtureDb(const std::string& path);
  ~FixtureDb();
  FixtureDb(const FixtureDb&) = delete;
  FixtureDb& operator=(const FixtureDb&) = delete;

  /** Inserts or replaces the row of `fixture.name`. @throws std::runtime_error. */
  void Put(const core::Fixture& fixture);

  /** Every stored version. Rows that no longer decode are skipped and reported in `errors`. */
  std::vector<core::Fixture> LoadAll(std::vector<std::string>* errors = nullptr) const;

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* put_ = nullptr;
};

}  // namespace jig::store
