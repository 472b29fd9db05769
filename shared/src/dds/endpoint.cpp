#include <jig/dds/endpoint.h>
#include <jig/dds/participant.h>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <iostream>
#include <stdexcept>

namespace jig::dds {

using namespace eprosima::fastdds::dds;

void Reader::Open(Participant& participant, Topic* topic, const DataReaderQos& qos,
                  DataReaderListener* listener, const StatusMask& mask, const std::string& what,
                  Subscriber* subscriber) {
  if (reader_) throw std::runtime_error("the " + what + " reader is already open");
  subscriber_ = subscriber ? subscriber : participant.subscriber();
  if (!participant.CreateReader(topic, qos, listener, mask, &reader_, subscriber_)) {
    throw std::runtime_error("Fast DDS refused to create the " + what + " reader");
  }
}

void Reader::Close() {
  if (!reader_) return;
  DataReader* reader = reader_;
  // The listener first: no callback may run into an owner being destroyed.
  if (reader->set_listener(nullptr) != ReturnCode_t::RETCODE_OK) {
    std::cerr << "jig: Fast DDS refused to detach the listener of a "
              << reader->get_topicdescription()->get_name() << " reader\n";
  }
  const std::string topic = reader->get_topicdescription()->get_name();
  if (subscriber_->delete_datareader(reader) != ReturnCode_t::RETCODE_OK) {
    std::cerr << "jig: Fast DDS refused to delete a " << topic << " reader\n";
  }
  reader_ = nullptr;
}

void Writer::Open(Participant& participant, Topic* topic, const DataWriterQos& qos,
                  const std::string& what, DataWriterListener* listener, const StatusMask& mask,
                  Publisher* publisher) {
  if (writer_) throw std::runtime_error("the " + what + " writer is already open");
  if (const SecurityIdentity* id = participant.security(); id && !id->MayWrite(topic->get_name())) {
    refusal_ = id->WriteRefusal(topic->get_name());
    return;
  }
  refusal_.clear();
  publisher_ = publisher ? publisher : participant.publisher();
  writer_ = participant.CreateWriter(topic, qos, listener, mask, publisher_);
  if (!writer_) throw std::runtime_error("Fast DDS refused to create the " + what + " writer");
}

void Writer::Close() {
  if (!writer_) return;
  DataWriter* writer = writer_;
  if (writer->set_listener(nullptr) != ReturnCode_t::RETCODE_OK) {
    std::cerr << "jig: Fast DDS refused to detach the listener of a "
              << writer->get_topic()->get_name() << " writer\n";
  }
  const std::string topic = writer->get_topic()->get_name();
  if (publisher_->delete_datawriter(writer) != ReturnCode_t::RETCODE_OK) {
    std::cerr << "jig: Fast DDS refused to delete a " << topic << " writer\n";
  }
  writer_ = nullptr;
}

void Writer::CheckMayWrite() const {
  if (!refusal_.empty()) throw std::runtime_error(refusal_);
}

void Writer::Write(void* sample, const std::string& what) {
  CheckMayWrite();
  if (!writer_ || !writer_->write(sample)) {
    throw std::runtime_error("Fast DDS refused to write " + what);
  }
}

int Writer::MatchedReaders() const {
  PublicationMatchedStatus status;
  if (!writer_ || writer_->get_publication_matched_status(status) != ReturnCode_t::RETCODE_OK) {
    return 0;
  }
  return status.current_count;
}

}  // namespace jig::dds
