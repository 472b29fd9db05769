#pragma once

#include <jig/dds/endpoint.h>
#include <jig/dds/participant.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace jig::dds {

/** One line said on the voice loop. */
struct ChatLine {
  std::string operator_name;
  std::string text;
  std::int64_t stamp_ns = 0;  ///< wall clock, ns since the epoch
};

/** The operators' voice loop on `jig/chat`: reliable and transient-local, every
 * line kept, so an operator who joins late still hears what was said. */
class ChatChannel {
 public:
  /** `on_line` is called (from a DDS thread) for every line another session says.
   * @throws std::runtime_error if Fast DDS refuses the reader or writer. */
  ChatChannel(Participant& participant, std::string operator_name, std::uint64_t session,
              std::function<void(const ChatLine&)> on_line);
  ~ChatChannel();
  ChatChannel(const ChatChannel&) = delete;
  ChatChannel& operator=(const ChatChannel&) = delete;

  /** Says `text` to everyone (and records it here).
   * @throws std::invalid_argument for an empty text. */
  void Say(const std::string& text);
  /** Waits until every matched reader acknowledged what was said (before leaving). */
  void Flush(std::chrono::milliseconds timeout);
  /** Every line heard so far, this session's own included, in arrival order. */
  std::vector<ChatLine> lines() const;
  /** Waits until `done(lines)` is true or `timeout` passed; false on timeout. */
  bool WaitUntil(const std::function<bool(const std::vector<ChatLine>&)>& done,
                 std::chrono::milliseconds timeout) const;

 private:
  class Listener;
  void OnData();
  void Add(ChatLine line);

  Participant& participant_;
  std::string operator_;
  std::uint64_t session_;
  std::function<void(const ChatLine&)> on_line_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::vector<ChatLine> lines_;
  std::uint32_t seq_ = 0;
  // Last: the reader goes first, before what its listener uses.
  std::unique_ptr<Listener> listener_;
  Writer writer_;
  Reader reader_;
};

}  // namespace jig::dds
