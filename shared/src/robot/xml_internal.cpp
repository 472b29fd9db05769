#include "xml_internal.h"

#include <cstdlib>
#include <cstring>

namespace jig::robot::internal {
namespace {

constexpr int kMaxDepth = 256;

bool IsNameStart(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':' ||
         static_cast<unsigned char>(c) >= 0x80;
}
bool IsNameChar(char c) {
  return IsNameStart(c) || (c >= '0' && c <= '9') || c == '-' || c == '.';
}
bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

class Parser {
 public:
  explicit Parser(const std::string& text) : text_(text) {}

  XmlElement Document() {
    // A UTF-8 byte order mark.
    if (text_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = 3;
    SkipMisc(/*allow_doctype=*/true);
    if (AtEnd()) Fail("no root element");
    if (Peek() != '<') Fail("expected '<' (text before the root element)");
    XmlElement root = Element(0);
    SkipMisc(/*allow_doctype=*/false);
    if (!AtEnd()) Fail("content after the root element <" + root.name + ">");
    return root;
  }

 private:
  [[noreturn]] void Fail(const std::string& reason) const { throw XmlError(line_, reason); }

  bool AtEnd() const { return pos_ >= text_.size(); }
  char Peek() const { return AtEnd() ? '\0' : text_[pos_]; }
  bool StartsWith(const char* s) const { return text_.compare(pos_, std::strlen(s), s) == 0; }
  void Advance(size_t n = 1) {
    for (size_t i = 0; i < n && pos_ < text_.size(); ++i, ++pos_) {
      if (text_[pos_] == '\n') ++line_;
    }
  }
  void SkipSpace() {
    while (!AtEnd() && IsSpace(Peek())) Advance();
  }
  // Skips up to and past `terminator`; fails with `what` at the opening line if absent.
  void SkipPast(const char* terminator, const std::string& what) {
    const int opened = line_;
    const size_t end = text_.find(terminator, pos_);
    if (end == std::string::npos) throw XmlError(opened, "unterminated " + what);
    Advance(end + std::strlen(terminator) - pos_);
  }

  // Whitespace, comments and processing instructions (and a DOCTYPE in the prolog).
  void SkipMisc(bool allow_doctype) {
    while (true) {
      SkipSpace();
      if (StartsWith("<!--")) {
        Advance(4);
        SkipPast("-->", "comment");
      } else if (StartsWith("<?")) {
        Advance(2);
        SkipPast("?>", "processing instruction");
      } else if (allow_doctype && StartsWith("<!DOCTYPE")) {
        SkipDoctype();
      } else {
        return;
      }
    }
  }

  void SkipDoctype() {
    const int opened = line_;
    int bracket = 0;
    while (!AtEnd()) {
      const char c = Peek();
      Advance();
      if (c == '[') ++bracket;
      if (c == ']') --bracket;
      if (c == '>' && bracket <= 0) return;
    }
    throw XmlError(opened, "unterminated DOCTYPE");
  }

  std::string Name(const char* what) {
    if (!IsNameStart(Peek())) {
      if (AtEnd()) Fail(std::string("unexpected end of document, expected ") + what);
      Fail(std::string("expected ") + what + ", got '" + Peek() + "'");
    }
    const size_t start = pos_;
    while (!AtEnd() && IsNameChar(Peek())) Advance();
    return text_.substr(start, pos_ - start);
  }

  std::string AttributeValue() {
    const char quote = Peek();
    if (quote != '"' && quote != '\'') Fail("expected a quoted attribute value");
    Advance();
    std::string value;
    while (true) {
      if (AtEnd()) Fail("unterminated attribute value");
      const char c = Peek();
      if (c == quote) break;
      if (c == '<') Fail("'<' in an attribute value");
      if (c == '&') {
        value += Entity();
        continue;
      }
      value += c;
      Advance();
    }
    Advance();
    return value;
  }

  std::string Entity() {
    const size_t end = text_.find(';', pos_);
    if (end == std::string::npos || end - pos_ > 10) Fail("'&' not starting an entity reference");
    const std::string entity = text_.substr(pos_ + 1, end - pos_ - 1);
    std::string out;
    if (entity == "lt") out = "<";
    else if (entity == "gt") out = ">";
    else if (entity == "amp") out = "&";
    else if (entity == "quot") out = "\"";
    else if (entity == "apos") out = "'";
    else if (entity.size() > 1 && entity[0] == '#') {
      // Numeric references: ASCII only (URDF attributes are names and numbers).
      char* rest = nullptr;
      const bool hex = entity[1] == 'x';
      const long code = std::strtol(entity.c_str() + (hex ? 2 : 1), &rest, hex ? 16 : 10);
      if (*rest != '\0' || code <= 0 || code > 127) Fail("unsupported character reference &" + entity + ";");
      out = std::string(1, static_cast<char>(code));
    } else {
      Fail("unknown entity &" + entity + ";");
    }
    Advance(end + 1 - pos_);
    return out;
  }

  // At '<' of a start tag.
  XmlElement Element(int depth) {
    if (depth > kMaxDepth) Fail("elements nested too deeply");
    XmlElement element;
    element.line = line_;
    Advance();  // '<'
    element.name = Name("an element name after '<'");
    while (true) {
      const bool spaced = IsSpace(Peek());
      SkipSpace();
      if (AtEnd()) Fail("unexpected end of document in the tag <" + element.name + ">");
      if (StartsWith("/>")) {
        Advance(2);
        return element;
      }
      if (Peek() == '>') {
        Advance();
        break;
      }
      if (!spaced) Fail("expected whitespace, '>' or '/>' in the tag <" + element.name + ">");
      const std::string key = Name("an attribute name");
      SkipSpace();
      if (Peek() != '=') Fail("expected '=' after the attribute name '" + key + "'");
      Advance();
      SkipSpace();
      std::string value = AttributeValue();
      if (element.Attribute(key) != nullptr) {
        Fail("duplicate attribute '" + key + "' in <" + element.name + ">");
      }
      element.attributes.emplace_back(key, std::move(value));
    }
    // Content.
    while (true) {
      const size_t next = text_.find('<', pos_);
      if (next == std::string::npos) {
        Advance(text_.size() - pos_);
        Fail("unexpected end of document: <" + element.name + "> opened on line " +
             std::to_string(element.line) + " is not closed");
      }
      Advance(next - pos_);
      if (StartsWith("<!--")) {
        Advance(4);
        SkipPast("-->", "comment");
      } else if (StartsWith("<![CDATA[")) {
        Advance(9);
        SkipPast("]]>", "CDATA section");
      } else if (StartsWith("<?")) {
        Advance(2);
        SkipPast("?>", "processing instruction");
      } else if (StartsWith("</")) {
        Advance(2);
        const std::string closing = Name("an element name after '</'");
        SkipSpace();
        if (Peek() != '>') Fail("expected '>' after </" + closing);
        if (closing != element.name) {
          Fail("closing tag </" + closing + "> does not match <" + element.name +
               "> opened on line " + std::to_string(element.line));
        }
        Advance();
        return element;
      } else {
        element.children.push_back(Element(depth + 1));
      }
    }
  }

  const std::string& text_;
  size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace

const std::string* XmlElement::Attribute(const std::string& key) const {
  for (const auto& [k, v] : attributes) {
    if (k == key) return &v;
  }
  return nullptr;
}

std::vector<const XmlElement*> XmlElement::Children(const std::string& child) const {
  std::vector<const XmlElement*> out;
  for (const XmlElement& c : children) {
    if (c.name == child) out.push_back(&c);
  }
  return out;
}

const XmlElement* XmlElement::Child(const std::string& child) const {
  for (const XmlElement& c : children) {
    if (c.name == child) return &c;
  }
  return nullptr;
}

XmlElement ParseXml(const std::string& text) { return Parser(text).Document(); }

}  // namespace jig::robot::internal
