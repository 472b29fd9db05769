#pragma once

#include <string>

namespace jig::core {

/** The parent frame of a fixture: `world`, `link:<robot link>` or `fixture:<name>`. */
struct FrameRef {
  enum class Kind { kWorld, kLink, kFixture };
  Kind kind = Kind::kWorld;
  std::string name;  ///< empty for kWorld

  static FrameRef World() { return FrameRef{}; }
  static FrameRef Link(std::string link) { return FrameRef{Kind::kLink, std::move(link)}; }
  static FrameRef OfFixture(std::string fixture) {
    return FrameRef{Kind::kFixture, std::move(fixture)};
  }

  /** @throws std::invalid_argument quoting `text` when it is not `world`,
   *         `link:<name>` or `fixture:<name>` with a valid name. */
  static FrameRef Parse(const std::string& text);
  std::string ToString() const;

  bool operator==(const FrameRef& other) const { return kind == other.kind && name == other.name; }
  bool operator!=(const FrameRef& other) const { return !(*this == other); }
};

/** True for names made of letters, digits, '_' and '-', starting with a letter,
 * at most 64 characters (fixture names are DDS keys and command-line words). */
bool IsValidName(const std::string& name);

/** @throws std::invalid_argument quoting `name` unless IsValidName(name). */
void CheckName(const std::string& name);

}  // namespace jig::core
