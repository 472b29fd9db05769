#include <fastdds/rtps/common/SerializedPayload.h>
#include <jig/dds/fixture_conversion.h>
#include <jig/idl/fixturePubSubTypes.h>
#include <jig/store/fixture_db.h>
#include <sqlite3.h>

#include <cstring>
#include <stdexcept>

namespace jig::store {
namespace {

void Check(int rc, sqlite3* db, const std::string& path, const std::string& what) {
  if (rc != SQLITE_OK && rc != SQLITE_DONE && rc != SQLITE_ROW) {
    throw std::runtime_error("fixture database " + path + ": " + what + ": " +
                             (db ? sqlite3_errmsg(db) : sqlite3_errstr(rc)));
  }
}

}  // namespace

FixtureDb::FixtureDb(const std::string& path) : path_(path) {
  int rc = sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  if (rc != SQLITE_OK) {
    std::string reason = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw std::runtime_error("cannot open fixture database " + path + ": " + reason);
  }
  try {
    Check(sqlite3_exec(db_, "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;", nullptr, nullptr,
                       nullptr),
          db_, path_, "setting WAL mode");
    Check(sqlite3_exec(db_,
                       "CREATE TABLE IF NOT EXISTS fixtures (name TEXT PRIMARY KEY, "
                       "generation INTEGER, revision INTEGER, author TEXT, deleted INTEGER, "
                       "cdr BLOB NOT NULL)",
                       nullptr, nullptr, nullptr),
          db_, path_, "creating the table (is it a jig fixture database?)");
    Check(sqlite3_prepare_v2(db_,
                             "INSERT OR REPLACE INTO fixtures (name, generation, revision, author, "
                             "deleted, cdr) VALUES (?, ?, ?, ?, ?, ?)",
                             -1, &put_, nullptr),
          db_, path_, "preparing");
  } catch (...) {
    sqlite3_finalize(put_);
    sqlite3_close(db_);
    throw;
  }
}

FixtureDb::~FixtureDb() {
  sqlite3_finalize(put_);
  sqlite3_close(db_);
}

void FixtureDb::Put(const core::Fixture& fixture) {
  idl::FixtureMsg msg = dds::ToMsg(fixture);
  idl::FixtureMsgPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  if (!type.serialize(&msg, &payload)) {
    throw std::runtime_error("cannot encode fixture '" + fixture.name + "'");
  }
  sqlite3_reset(put_);
  sqlite3_bind_text(put_, 1, fixture.name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int64(put_, 2, fixture.stamp.generation);
  sqlite3_bind_int64(put_, 3, static_cast<sqlite3_int64>(fixture.stamp.revision));
  sqlite3_bind_text(put_, 4, fixture.stamp.author.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int(put_, 5, fixture.deleted ? 1 : 0);
  sqlite3_bind_blob(put_, 6, payload.data, static_cast<int>(payload.length), SQLITE_TRANSIENT);
  Check(sqlite3_step(put_), db_, path_, "writing fixture '" + fixture.name + "'");
}

std::vector<core::Fixture> FixtureDb::LoadAll(std::vector<std::string>* errors) const {
  std::vector<core::Fixture> out;
  sqlite3_stmt* stmt = nullptr;
  Check(sqlite3_prepare_v2(db_, "SELECT name, cdr FROM fixtures ORDER BY name", -1, &stmt, nullptr),
        db_, path_, "reading");
  idl::FixtureMsgPubSubType type;
  while (sqlite3_step(stmt) == SQLITE_ROW) {
    const std::string name = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
    const void* blob = sqlite3_column_blob(stmt, 1);
    const int size = sqlite3_column_bytes(stmt, 1);
    try {
      eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
      std::memcpy(payload.data, blob, static_cast<std::size_t>(size));
      payload.length = static_cast<std::uint32_t>(size);
      idl::FixtureMsg msg;
      if (!type.deserialize(&payload, &msg)) throw std::runtime_error("undecodable row");
      out.push_back(dds::FromMsg(msg));
    } catch (const std::exception& e) {
      if (errors) errors->push_back("row '" + name + "': " + e.what());
    }
  }
  sqlite3_finalize(stmt);
  return out;
}

}  // namespace jig::store
