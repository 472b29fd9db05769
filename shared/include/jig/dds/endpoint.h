#pragma once

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <string>

namespace eprosima::fastdds::dds {
class DataReader;
class DataReaderListener;
class DataWriter;
class DataWriterListener;
class Publisher;
class Subscriber;
class Topic;
}  // namespace eprosima::fastdds::dds

namespace jig::dds {

class Participant;

/** Owns one DataReader: the only way jig creates and deletes readers. Open() goes
 * through Participant::CreateReader (so the reader's callbacks are serialized and
 * the reader is known before its listener runs); Close() and the destructor
 * detach the listener first, then delete the reader, and log a refused delete.
 * Not movable: the reader's address is handed to Fast DDS before it returns. */
class Reader {
 public:
  Reader() = default;
  ~Reader() { Close(); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /** Creates the reader of `topic` in `subscriber` (default: the participant's).
   * @throws std::runtime_error naming `what` when Fast DDS refuses, or when open. */
  void Open(Participant& participant, eprosima::fastdds::dds::Topic* topic,
            const eprosima::fastdds::dds::DataReaderQos& qos,
            eprosima::fastdds::dds::DataReaderListener* listener,
            const eprosima::fastdds::dds::StatusMask& mask, const std::string& what,
            eprosima::fastdds::dds::Subscriber* subscriber = nullptr);
  /** Detaches the listener (no callback runs after this returns) and deletes the reader. */
  void Close();

  eprosima::fastdds::dds::DataReader* get() const { return reader_; }
  eprosima::fastdds::dds::DataReader* operator->() const { return reader_; }
  explicit operator bool() const { return reader_ != nullptr; }

 private:
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
};

/** Owns one DataWriter, created through Participant::CreateWriter; every write is
 * checked. Under DDS Security a writer the permissions do not allow is not created
 * (Fast DDS would refuse it without a reason): the writer stays closed and every
 * write throws the refusal, e.g. "operator 'X' (observer) may not write fixtures". */
class Writer {
 public:
  Writer() = default;
  ~Writer() { Close(); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /** Creates the writer of `topic` in `publisher` (default: the participant's), unless
   * the participant's permissions refuse it (see refusal()).
   * @throws std::runtime_error naming `what` when Fast DDS refuses, or when open. */
  void Open(
      Participant& participant, eprosima::fastdds::dds::Topic* topic,
      const eprosima::fastdds::dds::DataWriterQos& qos, const std::string& what,
      eprosima::fastdds::dds::DataWriterListener* listener = nullptr,
      const eprosima::fastdds::dds::StatusMask& mask = eprosima::fastdds::dds::StatusMask::none(),
      eprosima::fastdds::dds::Publisher* publisher = nullptr);
  void Close();

  /** Writes `sample` (an IDL message).
   * @throws std::runtime_error with refusal() when the permissions refuse this writer,
   *         "Fast DDS refused to write WHAT" when the write fails. */
  void Write(void* sample, const std::string& what);
  /** @throws std::runtime_error with refusal() when there is one. */
  void CheckMayWrite() const;
  /** Why the permissions refuse this writer; empty when they do not. */
  const std::string& refusal() const { return refusal_; }
  /** Readers currently matched. */
  int MatchedReaders() const;

  eprosima::fastdds::dds::DataWriter* get() const { return writer_; }
  eprosima::fastdds::dds::DataWriter* operator->() const { return writer_; }
  explicit operator bool() const { return writer_ != nullptr; }

 private:
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  std::string refusal_;
};

}  // namespace jig::dds
