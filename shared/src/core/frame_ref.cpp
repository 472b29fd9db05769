#include <jig/core/frame_ref.h>

#include <cctype>
#include <stdexcept>

namespace jig::core {
namespace {

constexpr size_t kMaxNameLength = 64;

}  // namespace

FrameRef FrameRef::Parse(const std::string& text) {
  if (text == "world") return World();
  const auto colon = text.find(':');
  const std::string prefix = colon == std::string::npos ? "" : text.substr(0, colon);
  if (prefix != "link" && prefix != "fixture") {
    throw std::invalid_argument("frame \"" + text +
                                "\" is not world, link:<name> or fixture:<name>");
  }
  const std::string name = text.substr(colon + 1);
  if (!IsValidName(name)) {
    throw std::invalid_argument("frame \"" + text + "\": '" + name +
                                "' is not a valid name (letters, digits, '_' and '-', starting "
                                "with a letter, at most 64 characters)");
  }
  return prefix == "link" ? Link(name) : OfFixture(name);
}

std::string FrameRef::ToString() const {
  switch (kind) {
    case Kind::kWorld:
      return "world";
    case Kind::kLink:
      return "link:" + name;
    case Kind::kFixture:
      return "fixture:" + name;
  }
  return "world";
}

bool IsValidName(const std::string& name) {
  if (name.empty() || name.size() > kMaxNameLength) return false;
  // std::isalpha would accept locale letters; names are ASCII words.
  auto is_letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  if (!is_letter(name[0])) return false;
  for (char c : name) {
    if (!is_letter(c) && !(c >= '0' && c <= '9') && c != '_' && c != '-') return false;
  }
  return true;
}

void CheckName(const std::string& name) {
  if (!IsValidName(name)) {
    throw std::invalid_argument("'" + name +
                                "' is not a valid name (letters, digits, '_' and '-', starting "
                                "with a letter, at most 64 characters)");
  }
}

}  // namespace jig::core
