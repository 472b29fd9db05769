#pragma once

#include <map>
#include <string>
#include <vector>

namespace jig::client {

/** One command line split into words. Double quotes group words
 * (`pose="1 2 3 0 0 0"` is one word `pose=1 2 3 0 0 0`); `#` outside quotes
 * starts a comment. */
struct CommandLine {
  std::vector<std::string> positional;         ///< words without '='
  std::map<std::string, std::string> options;  ///< key=value words, in any order
  std::vector<std::string> option_order;       ///< keys as written

  /** @throws std::invalid_argument for an unterminated quote, an empty key
   *         ("=3"), or a key given twice. */
  static CommandLine Parse(const std::string& line);

  /** The same from words already split (so a line is split once).
   * @throws std::invalid_argument for an empty key or a key given twice. */
  static CommandLine FromWords(const std::vector<std::string>& words);

  bool empty() const { return positional.empty() && options.empty(); }
};

/** Splits `line` into words the way CommandLine::Parse does, keeping `key=value`
 * words whole. @throws std::invalid_argument for an unterminated quote. */
std::vector<std::string> SplitWords(const std::string& line);

/** Parses a duration in seconds ("2", "0.5"); @throws std::invalid_argument naming `what`. */
double ParseSeconds(const std::string& what, const std::string& text);

}  // namespace jig::client
