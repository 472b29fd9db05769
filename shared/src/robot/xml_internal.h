#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace jig::robot::internal {

// A minimal XML element tree, enough for URDF: elements, attributes, comments,
// processing instructions, CDATA and a DOCTYPE (skipped). Text content is
// dropped. It exists to report syntax errors with line numbers (urdfdom's
// TinyXML reports none) and to read the elements urdfdom ignores
// (<disable_collisions>) in document order.
struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::vector<XmlElement> children;
  int line = 0;  // 1-based line of the '<' that opens the element

  // The attribute's value, or nullptr when absent.
  const std::string* Attribute(const std::string& key) const;
  // Children named `child`, in document order.
  std::vector<const XmlElement*> Children(const std::string& child) const;
  // The first child named `child`, or nullptr.
  const XmlElement* Child(const std::string& child) const;
};

// A syntax error: `what()` is "line N: reason".
class XmlError : public std::runtime_error {
 public:
  XmlError(int line, const std::string& reason)
      : std::runtime_error("line " + std::to_string(line) + ": " + reason), line_(line) {}
  int line() const { return line_; }

 private:
  int line_;
};

// Parses a whole document and returns its root element.
// @throws XmlError for text that is not well-formed XML.
XmlElement ParseXml(const std::string& text);

}  // namespace jig::robot::internal
