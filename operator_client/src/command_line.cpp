#include <jig/client/command_line.h>
#include <jig/core/text.h>
#include <jig/core/words.h>

#include <cmath>
#include <stdexcept>

namespace jig::client {

std::vector<std::string> SplitWords(const std::string& line) {
  try {
    return core::SplitWords(line);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + " in: " + line);
  }
}

CommandLine CommandLine::Parse(const std::string& line) { return FromWords(SplitWords(line)); }

CommandLine CommandLine::FromWords(const std::vector<std::string>& words) {
  CommandLine cmd;
  for (const std::string& word : words) {
    const auto eq = word.find('=');
    // ">=" belongs to a comparison word such as revision>=3.
    if (eq == std::string::npos) {
      cmd.positional.push_back(word);
      continue;
    }
    std::string key = word.substr(0, eq);
    std::string value = word.substr(eq + 1);
    if (!key.empty() && key.back() == '>') {
      key.pop_back();
      key += ">";
    }
    if (key.empty()) throw std::invalid_argument("missing name before '=' in '" + word + "'");
    if (cmd.options.count(key)) throw std::invalid_argument("'" + key + "' is given twice");
    cmd.options[key] = value;
    cmd.option_order.push_back(key);
  }
  return cmd;
}

double ParseSeconds(const std::string& what, const std::string& text) {
  double value = NAN;
  if (!core::ParseNumberToken(text, false, &value) || !std::isfinite(value) || value < 0) {
    throw std::invalid_argument(what + " must be a number of seconds >= 0 (got '" + text + "')");
  }
  return value;
}

}  // namespace jig::client
