#include "multiarm/io/json_guard.hpp"

#include <unordered_set>
#include <vector>

#include "multiarm/core/error.hpp"
#include "multiarm/core/read_file.hpp"

namespace multiarm::io {

namespace {

using json = nlohmann::json;

constexpr std::size_t kMaxKeyShown = 40;        // longer keys are cut in messages
constexpr std::size_t kMaxPathShown = 8;        // key path elements shown (the first ones)
constexpr std::size_t kMaxParserMessage = 160;  // nlohmann's message quotes the last token read

std::string cut(const std::string& s, std::size_t max_chars) {
  return s.size() <= max_chars ? s : s.substr(0, max_chars) + "...";
}

/// Thrown from inside the SAX parse (nlohmann lets a handler's exception through).
struct GuardFailure {
  std::string message;
};

/// SAX handler: a stack of the open arrays and objects, with the keys seen in each object.
class Guard : public nlohmann::json_sax<json> {
 public:
  explicit Guard(const JsonLimits& limits) : limits_(limits) {}

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(false); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    Frame& f = stack_.back();
    f.has_key = false;  // a message names the object, not its previous member
    if (!f.keys.insert(k).second) {
      throw GuardFailure{"duplicate key '" + cut(k, kMaxKeyShown) + "' in " + path() +
                         " (a JSON reader would keep one of them silently)"};
    }
    f.key = k;
    f.has_key = true;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) override {
    throw GuardFailure{"not valid JSON: " + cut(e.what(), kMaxParserMessage)};
  }

 private:
  struct Frame {
    bool object = false;
    std::size_t index = 0;  // array: the next element's index
    std::string key;        // object: the key of the value being read
    bool has_key = false;   // object: key is set (a member's value is being read)
    std::unordered_set<std::string> keys;
  };

  /// "robots[1].points" for the current position (the first kMaxPathShown elements).
  std::string path() const {
    std::string p;
    std::size_t shown = 0;
    for (const Frame& f : stack_) {
      if (shown == kMaxPathShown) return "'" + p + "...'";
      if (f.object) {
        if (!f.has_key) break;
        p += (p.empty() ? "" : ".") + cut(f.key, kMaxKeyShown);
      } else {
        if (f.index == 0) break;
        p += "[" + std::to_string(f.index - 1) + "]";
      }
      ++shown;
    }
    return p.empty() ? "(root)" : "'" + p + "'";
  }

  void element() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().index;
  }
  bool value() {
    element();
    return true;
  }
  bool open(bool object) {
    element();
    if (static_cast<int>(stack_.size()) >= limits_.max_depth) {
      throw GuardFailure{"nested deeper than " + std::to_string(limits_.max_depth) + " levels (the limit) under " +
                         path()};
    }
    Frame f;
    f.object = object;
    stack_.push_back(std::move(f));
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }

  const JsonLimits& limits_;
  std::vector<Frame> stack_;
};

}  // namespace

std::string readJsonFile(const std::string& path, const JsonLimits& limits) {
  return readFileCapped(path, limits.max_bytes, "JSON");
}

void checkJson(const std::string& text, const std::string& source, const JsonLimits& limits) {
  if (text.size() > limits.max_bytes) {
    throw Error(source + ": JSON file is larger than the limit of " + formatByteLimit(limits.max_bytes));
  }
  Guard guard(limits);
  try {
    json::sax_parse(text, &guard);
  } catch (const GuardFailure& f) {
    throw Error(source + ": " + f.message);
  }
}

json parseJson(const std::string& text, const std::string& source, const JsonLimits& limits) {
  checkJson(text, source, limits);
  try {
    return json::parse(text);
  } catch (const json::exception& e) {  // checked above; kept so no parser exception leaves the guard
    throw Error(source + ": not valid JSON: " + cut(e.what(), kMaxParserMessage));
  }
}

json readAndParseJson(const std::string& path, const JsonLimits& limits) {
  return parseJson(readJsonFile(path, limits), path, limits);
}

std::string shownJson(const json& value, std::size_t max_chars) {
  switch (value.type()) {
    case json::value_t::array:
      return "an array of " + std::to_string(value.size()) + (value.size() == 1 ? " element" : " elements");
    case json::value_t::object:
      return "an object with " + std::to_string(value.size()) + (value.size() == 1 ? " member" : " members");
    case json::value_t::string: {
      const std::string& s = value.get_ref<const std::string&>();
      // replace: a cut may split a UTF-8 sequence, and the value may not be UTF-8 at all
      const auto quoted = [](const std::string& t) {
        return json(t).dump(-1, ' ', false, json::error_handler_t::replace);
      };
      return s.size() <= max_chars ? quoted(s) : quoted(s.substr(0, max_chars)) + "...";
    }
    case json::value_t::binary:
      return "binary data";
    case json::value_t::discarded:
      return "a discarded value";
    default:
      return value.dump();  // null, boolean, number: short
  }
}

}  // namespace multiarm::io
