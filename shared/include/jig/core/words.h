#pragma once

#include <string>
#include <vector>

namespace jig::core {

/** Splits a line into words the way jig's command line and scene files do:
 * whitespace separates words, double quotes group words (and are removed),
 * `#` outside a word starts a comment. `key="a b"` is one word `key=a b`.
 * @throws std::invalid_argument "unterminated quote". */
std::vector<std::string> SplitWords(const std::string& line);

}  // namespace jig::core
