#pragma once

#include <jig/dds/endpoint.h>
#include <jig/dds/fact_conversion.h>
#include <jig/dds/participant.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace jig::dds {

/** The world-model facts on `jig/facts` ("hole1.has_bolt holds"), shared by every
 * operator: reliable and transient-local, so a client that joins late gets every fact;
 * for each fact the latest setting wins (FactSetting::Newer), whoever made it. */
class FactChannel {
 public:
  /** `on_fact` is called (from a DDS thread) for every setting of another session that
   * changes what this channel holds.
   * @throws std::runtime_error if Fast DDS refuses the reader or writer. */
  FactChannel(Participant& participant, std::string operator_name, std::uint64_t session,
              std::function<void(const FactSetting&)> on_fact = {});
  ~FactChannel();
  FactChannel(const FactChannel&) = delete;
  FactChannel& operator=(const FactChannel&) = delete;

  /** Sets fact `name` (the caller has checked the name) for every operator, and here.
   * @throws std::runtime_error when this participant may not write facts, with why. */
  FactSetting Set(const std::string& name, bool holds);
  /** The latest setting of every fact heard of, by name. */
  std::map<std::string, FactSetting> settings() const;
  /** The names of the facts that hold, sorted. */
  std::vector<std::string> holding() const;
  /** Waits until `done(settings)` is true or `timeout` passed; false on timeout. */
  bool WaitUntil(const std::function<bool(const std::map<std::string, FactSetting>&)>& done,
                 std::chrono::milliseconds timeout) const;
  /** Waits until every matched reader acknowledged what was set (before leaving). */
  void Flush(std::chrono::milliseconds timeout);

 private:
  class Listener;
  void OnData();
  bool Merge(const FactSetting& fact);

  Participant& participant_;
  std::string operator_;
  std::uint64_t session_;
  std::function<void(const FactSetting&)> on_fact_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::string, FactSetting> facts_;
  // Last: the reader goes first, before what its listener uses.
  std::unique_ptr<Listener> listener_;
  Writer writer_;
  Reader reader_;
};

}  // namespace jig::dds
