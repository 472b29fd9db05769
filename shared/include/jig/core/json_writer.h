#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace jig::core {

/** Builds one JSON object, key by key, in insertion order. */
class JsonObject {
 public:
  JsonObject& Add(const std::string& key, const std::string& value);
  JsonObject& Add(const std::string& key, const char* value);
  JsonObject& Add(const std::string& key, double value);
  JsonObject& Add(const std::string& key, std::int64_t value);
  JsonObject& Add(const std::string& key, std::uint64_t value);
  JsonObject& Add(const std::string& key, int value);
  JsonObject& Add(const std::string& key, bool value);
  JsonObject& Add(const std::string& key, const JsonObject& value);
  JsonObject& Add(const std::string& key, const std::vector<JsonObject>& values);
  JsonObject& Add(const std::string& key, const std::vector<std::string>& values);
  /** Adds `json` verbatim (must be valid JSON). */
  JsonObject& AddRaw(const std::string& key, const std::string& json);
  bool empty() const { return body_.empty(); }
  std::string str() const { return "{" + body_ + "}"; }

 private:
  void Key(const std::string& key);
  std::string body_;
};

/** `text` as a quoted JSON string. */
std::string JsonQuote(const std::string& text);

}  // namespace jig::core
