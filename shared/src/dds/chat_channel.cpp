#include <jig/core/clock.h>
#include <jig/dds/chat_channel.h>
#include <jig/dds/topics.h>
#include <jig/idl/chatPubSubTypes.h>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <iostream>
#include <stdexcept>

namespace jig::dds {

using namespace eprosima::fastdds::dds;

class ChatChannel::Listener : public DataReaderListener {
 public:
  explicit Listener(ChatChannel* owner) : owner_(owner) {}
  void on_data_available(DataReader*) override {
    try {
      owner_->OnData();
    } catch (const std::exception& e) {
      std::cerr << "jig: error while reading the voice loop: " << e.what() << '\n';
    } catch (...) {
    }
  }

 private:
  ChatChannel* owner_;
};

ChatChannel::ChatChannel(Participant& participant, std::string operator_name, std::uint64_t session,
                         std::function<void(const ChatLine&)> on_line)
    : participant_(participant),
      operator_(std::move(operator_name)),
      session_(session),
      on_line_(std::move(on_line)) {
  listener_ = std::make_unique<Listener>(this);
  Topic* topic = participant_.GetTopic(kChatTopic, TypeSupport(new idl::ChatMsgPubSubType()));
  writer_.Open(participant_, topic, ChatWriterQos(), "voice loop");
  reader_.Open(participant_, topic, ChatReaderQos(), listener_.get(), StatusMask::data_available(),
               "voice loop");
}

ChatChannel::~ChatChannel() = default;

void ChatChannel::Say(const std::string& text) {
  if (text.empty()) throw std::invalid_argument("say needs something to say");
  idl::ChatMsg msg;
  msg.operator_name(operator_);
  msg.session(session_);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    msg.seq(++seq_);
  }
  msg.text(text);
  msg.stamp_ns(core::WallClockNs());
  writer_.Write(&msg, "to the voice loop");
  Add({operator_, text, msg.stamp_ns()});
}

void ChatChannel::OnData() {
  idl::ChatMsg msg;
  SampleInfo info;
  while (reader_->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data || msg.session() == session_) continue;
    ChatLine line{msg.operator_name(), msg.text(), msg.stamp_ns()};
    Add(line);
    if (on_line_) on_line_(line);
  }
}

void ChatChannel::Add(ChatLine line) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    lines_.push_back(std::move(line));
  }
  changed_.notify_all();
}

void ChatChannel::Flush(std::chrono::milliseconds timeout) {
  const auto ms = timeout.count();
  // A reader that does not acknowledge in time is not waited for: leaving goes on.
  (void)writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
      static_cast<std::int32_t>(ms / 1000), static_cast<std::uint32_t>((ms % 1000) * 1000000)));
}

std::vector<ChatLine> ChatChannel::lines() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return lines_;
}

bool ChatChannel::WaitUntil(const std::function<bool(const std::vector<ChatLine>&)>& done,
                            std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return done(lines_); });
}

}  // namespace jig::dds
