#pragma once

#include <jig/teleprog/report.h>

#include <cstdint>
#include <string>
#include <vector>

namespace jig::teleprog {

/** One row of the cause table: for this error in this behavioural state, the
 * hard-coded best guess of what caused it (section 6 of Sayers and Paul: no
 * reasoning, the diagnosis is the operator's job). */
struct CauseEntry {
  ErrorKind error;
  BehaviourState state;
  std::uint8_t code;  ///< what the remote site sends; 0 is "no guess"
  const char* text;
};

/** Every row, by code (codes are 1, 2, ... in order). */
const std::vector<CauseEntry>& CauseTable();
/** The code of the row for (error, state); 0 when there is none. */
std::uint8_t GuessCause(ErrorKind error, BehaviourState state);
/** The text of `code`; "no guess for this error in this state" for 0.
 * @throws std::invalid_argument "unknown cause code 99 (known: 0 to 19)". */
std::string CauseText(std::uint8_t code);

}  // namespace jig::teleprog
