#pragma once

#include <jig/teleprog/command.h>
#include <jig/teleprog/report.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace jig::teleprog {

/** The compact wire encoding of commands, acknowledgements and actual samples
 * (little-endian, fixed point where a float would waste bytes). It is what the
 * DDS topics carry as their payload, so the bytes on the wire are these plus the
 * transport's headers (docs/teleprogramming.md has the totals).
 *
 * Command: 4 id, 2 seq, 1 type, 1 flags (contact expectation, label kind,
 * which optional blocks follow), then the label (1 length + the name for a
 * fixture, 4 for a contact id, nothing for the world), 12 target (3 float32, m),
 * and only when present: 6 direction (3 int16, /32767) and 4 contact range
 * (2 uint16, 0.1 mm), 1 + 4 per bounded force axis (an axis mask with the
 * verification bit, then int16 min and max at 0.1 N, the int16 extremes for an
 * unbounded side), 4 gripper range (2 uint16, 0.01 mm);
 * last 2 duration (uint16, ms). 22 bytes at least, kMaxCommandBytes at most.
 *
 * Ack: 4 id, 1 status, 1 flags, 12 actual (3 float32), 2 remote time (uint16,
 * 0.1 s, wraps), then 12 contact when there is one; a failure adds 1 kind, 1
 * axis and sign, 4 value (float32), 4 expected (float32), 1 state, 1 cause and
 * 24 before and after. kAckBytes without a contact, kFailureAckBytes at most (with its RTPS headers
 * 124).
 *
 * Actual sample: 4 command, 4 time (uint32, ms), 12 position (3 float32), 6
 * force (3 int16, 0.1 N), 1 flags: kSampleBytes. */
constexpr std::size_t kMinCommandBytes = 22;
constexpr std::size_t kMaxCommandBytes = 22 + 12 + 6 + 4 + 13 + 4;
constexpr std::size_t kAckBytes = 20;
constexpr std::size_t kFailureAckBytes = 20 + 12 + 36;
constexpr std::size_t kSampleBytes = 27;

/** A batch of commands in one sample (what the commands topic carries): 4 id and 2
 * sequence number of the first, then per command 1 length, 1 id and 1 sequence number
 * step from the one before, and its body as above but the target as 3 int16 at 0.1 mm
 * (so at most kMaxTargetM from its label). At most kMaxBatchBytes. */
constexpr std::size_t kMaxBatchBytes = 250;
constexpr double kMaxTargetM = 3.2;

/** @pre Validate(command) passes. Units are rounded to the wire's resolution. */
std::vector<std::uint8_t> EncodeCommand(const Command& command);
/** @throws std::invalid_argument "command bytes: ..." for a truncated, overlong or
 *         malformed buffer (the reason and the offset). */
Command DecodeCommand(const std::vector<std::uint8_t>& bytes);

/** @pre every command validates; ids (and sequence numbers) ascend by at most 255 from one
 * to the next. @throws std::invalid_argument "command batch: ..." when they do not, a
 * target is over kMaxTargetM or the batch is over kMaxBatchBytes. */
std::vector<std::uint8_t> EncodeCommandBatch(const std::vector<Command>& commands);
/** @throws std::invalid_argument "command batch bytes: ..." for a malformed buffer. */
std::vector<Command> DecodeCommandBatch(const std::vector<std::uint8_t>& bytes);
/** `commands` (in id order) in batches that EncodeCommandBatch takes, in order. */
std::vector<std::vector<Command>> SplitIntoBatches(const std::vector<Command>& commands);

std::vector<std::uint8_t> EncodeAck(const Ack& ack);
/** @throws std::invalid_argument "ack bytes: ..." */
Ack DecodeAck(const std::vector<std::uint8_t>& bytes);

std::vector<std::uint8_t> EncodeSample(const ActualSample& sample);
/** @throws std::invalid_argument "sample bytes: ..." */
ActualSample DecodeSample(const std::vector<std::uint8_t>& bytes);

/** A site report (what the actual-position topic carries): the actual sample as above
 * with bit 1 of its flags saying that acknowledgements follow: 4 the highest command id
 * received, 2 a mask of the 16 ids below it received, 1 a count of records, then per
 * record 4 id, 1 status (with a contact bit 0x10 and a failure bit 0x20), 6 actual (3
 * int16, 0.1 mm), 6 contact when there is one, and a failure's 1 kind, 1 axis and
 * sign, 4 value, 4 expected, 1 state, 1 cause, 6 before, 6 after. A record's remote
 * time is its sample's. @throws std::invalid_argument for over 255 records. */
std::vector<std::uint8_t> EncodeSiteReport(const SiteReport& report);
/** @throws std::invalid_argument "site report bytes: ..." */
SiteReport DecodeSiteReport(const std::vector<std::uint8_t>& bytes);
/** Bytes one record takes in a site report. */
std::size_t RecordBytes(const Ack& ack);

}  // namespace jig::teleprog
