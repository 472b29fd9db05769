#include <fmt/format.h>
#include <jig/teleprog/cause_table.h>

#include <stdexcept>

namespace jig::teleprog {

namespace {

using E = ErrorKind;
using S = BehaviourState;

// The hard-coded best guesses, one per (error, state) pair that can happen in the
// bolting task; codes are the row numbers.
const std::vector<CauseEntry> kTable = {
    {E::kEarlyContact, S::kInserting, 1, "missed the hole: the bolt is pushing on the surface"},
    {E::kUnexpectedForce, S::kInserting, 2,
     "the bolt is jammed at the hole's edge: the hole is not where the model has it"},
    {E::kNoContact, S::kInserting, 3, "the bolt fell out of the socket on the way"},
    {E::kEarlyContact, S::kApproach, 4,
     "something is above the expected surface: a bolt still in the hole, or the box is higher"},
    {E::kNoContact, S::kApproach, 5,
     "the surface is lower or further than the model has it, or the hole is empty"},
    {E::kUnexpectedForce, S::kApproach, 6, "the socket caught the edge of a bolt head"},
    {E::kUnexpectedContact, S::kFreeMotion, 7, "the tool hit something the model does not have"},
    {E::kUnexpectedForce, S::kFreeMotion, 8, "the tool hit something the model does not have"},
    {E::kUnexpectedContact, S::kCarrying, 9,
     "the carried bolt hit the box: the bolt is longer or the box higher than modelled"},
    {E::kUnexpectedForce, S::kCarrying, 10, "the carried bolt is snagged"},
    {E::kLostContact, S::kSliding, 11, "slid off the edge of the surface"},
    {E::kUnexpectedForce, S::kSliding, 12, "the tool caught on a bolt head or an edge"},
    {E::kGripperWidth, S::kGrasping, 13,
     "nothing (or the wrong thing) between the fingers: the bolt is not in the socket"},
    {E::kLostContact, S::kUnscrewing, 14, "the socket slipped off the bolt head"},
    {E::kTimeout, S::kUnscrewing, 15, "the bolt is seized: it does not turn"},
    {E::kLostContact, S::kScrewing, 16, "the bolt is not in the hole: the socket lifted off"},
    {E::kNoContact, S::kTapping, 17, "the bolt did not come out: the socket is empty"},
    {E::kEarlyContact, S::kTapping, 18, "something is still in the socket"},
    {E::kUnknownLabel, S::kFreeMotion, 19,
     "the command refers to a contact that did not happen at the remote site"},
};

}  // namespace

const std::vector<CauseEntry>& CauseTable() { return kTable; }

std::uint8_t GuessCause(ErrorKind error, BehaviourState state) {
  for (const auto& row : kTable) {
    if (row.error == error && row.state == state) return row.code;
  }
  if (error == ErrorKind::kUnknownLabel) return 19;
  return 0;
}

std::string CauseText(std::uint8_t code) {
  if (code == 0) return "no guess for this error in this state";
  if (code > kTable.size()) {
    throw std::invalid_argument(
        fmt::format("unknown cause code {} (known: 0 to {})", code, kTable.size()));
  }
  return kTable[code - 1].text;
}

}  // namespace jig::teleprog
