#include "multiarm/scene/yaml_guard.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <cstring>
#include <map>
#include <sstream>
#include <unordered_map>
#include <vector>

#include "multiarm/core/error.hpp"
#include "multiarm/core/read_file.hpp"

namespace multiarm::scene {

namespace {

constexpr std::size_t kMaxKeyShown = 40;  // longer keys are cut in messages
constexpr std::size_t kMaxPathShown = 8;  // path elements shown (the first ones)

std::string lineOf(const YAML::Mark& mark) { return std::to_string(mark.line + 1); }

std::string shortKey(const std::string& key) {
  return key.size() <= kMaxKeyShown ? key : key.substr(0, kMaxKeyShown) + "...";
}

/// Throws from inside yaml-cpp's parser (its own DeepRecursion does the same), carrying the message.
struct GuardFailure {
  std::string message;
};

/// The event handler: a stack of open collections with their keys, so every check can name
/// where it is. Memory is the depth of the stack plus the keys of the open maps.
class Guard : public YAML::EventHandler {
 public:
  explicit Guard(const YamlLimits& limits) : limits_(limits) {}

  void OnDocumentStart(const YAML::Mark&) override { ++documents_; }
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor, "~"); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string& value) override {
    leaf(mark, anchor, value);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    // An alias stands for its anchored node: counted expanded, so "billion laughs" hits the cap.
    const auto size = anchor_nodes_.find(anchor);
    const std::size_t nodes = size == anchor_nodes_.end() ? 1 : size->second;
    beforeNode();
    count(mark, nodes);
    afterNode();  // an alias is a whole node: a map's next node is a key again after one as value
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, anchor, true);
  }
  void OnMapEnd() override { close(); }

  int documents() const { return documents_; }

 private:
  struct Frame {
    bool map = false;
    bool expect_key = true;                          // map: the next node is a key
    std::size_t index = 0;                           // sequence: the next element's index
    std::string key;                                 // map: the key of the value being read ("" while reading a key)
    std::unordered_map<std::string, int> key_lines;  // map: key -> line (1-based)
    std::string key_error;                           // this collection is a key: the refusal
    YAML::anchor_t anchor = 0;
    std::size_t nodes_at_start = 0;
  };

  [[noreturn]] void fail(const std::string& what) { throw GuardFailure{what}; }

  /// "robots[1].base" for the current position (the first kMaxPathShown elements).
  std::string path() const {
    std::string p;
    std::size_t shown = 0;
    for (const Frame& f : stack_) {
      if (shown == kMaxPathShown) return p + "...";
      if (f.map) {
        if (f.expect_key) break;  // reading a key: the path ends at this map
        p += (p.empty() ? "" : ".") + shortKey(f.key);
      } else {
        if (f.index == 0) break;
        p += "[" + std::to_string(f.index - 1) + "]";
      }
      ++shown;
    }
    return p.empty() ? "the top level" : "'" + p + "'";
  }

  void count(const YAML::Mark& mark, std::size_t nodes) {
    nodes_ += nodes;
    if (nodes_ > limits_.max_nodes) {
      fail("more than " + std::to_string(limits_.max_nodes) + " YAML nodes (the limit), reached under " + path() +
           " at line " + lineOf(mark));
    }
  }

  /// A node starts in the innermost collection: a map alternates key and value.
  /// Returns whether the node is a key.
  bool beforeNode() {
    if (stack_.empty()) return false;
    Frame& f = stack_.back();
    if (!f.map) {
      ++f.index;
      return false;
    }
    return f.expect_key;
  }

  /// A node has ended in the innermost collection.
  void afterNode() {
    if (stack_.empty()) return;
    Frame& f = stack_.back();
    if (f.map) f.expect_key = !f.expect_key;
  }

  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string& value) {
    const bool is_key = beforeNode();
    count(mark, 1);
    if (is_key) {
      Frame& f = stack_.back();
      const int line = mark.line + 1;
      const auto [it, inserted] = f.key_lines.emplace(value, line);
      if (!inserted) {
        f.expect_key = true;  // so path() names the map, not a value
        fail("duplicate key '" + shortKey(value) + "' in " + path() + " at lines " + std::to_string(it->second) +
             " and " + std::to_string(line) + " (YAML would keep one of them silently)");
      }
      f.key = value;
    }
    if (anchor != 0) anchor_nodes_[anchor] = 1;
    afterNode();
  }

  void open(const YAML::Mark& mark, YAML::anchor_t anchor, bool map) {
    const bool is_key = beforeNode();
    std::string key_error;
    if (is_key) {
      // A map or list as a key (`? {a: 1}: v`): no multiarm file has one, and the loaders read
      // keys as names (yaml-cpp's conversion threw out of them: the scene fuzzer, issue #19).
      // Refused when it closes, so an unterminated deep document still gets the depth message.
      key_error = std::string("a ") + (map ? "map" : "list") + " used as a key in " + path() + " at line " +
                  lineOf(mark) + " (keys must be plain names)";
      stack_.back().key = "<complex key>";
    }
    count(mark, 1);
    if (static_cast<int>(stack_.size()) >= limits_.max_depth) {
      fail("nested deeper than " + std::to_string(limits_.max_depth) + " levels (the limit) under " + path() +
           " at line " + lineOf(mark));
    }
    Frame f;
    f.map = map;
    f.anchor = anchor;
    f.nodes_at_start = nodes_;
    f.key_error = std::move(key_error);
    stack_.push_back(std::move(f));
  }

  void close() {
    const Frame& f = stack_.back();
    if (!f.key_error.empty()) fail(f.key_error);
    if (f.anchor != 0) anchor_nodes_[f.anchor] = nodes_ - f.nodes_at_start + 1;
    stack_.pop_back();
    afterNode();
  }

  const YamlLimits& limits_;
  std::vector<Frame> stack_;
  std::map<YAML::anchor_t, std::size_t> anchor_nodes_;  // node count of each anchored node
  std::size_t nodes_ = 0;
  int documents_ = 0;
};

}  // namespace

std::string readYamlFile(const std::string& path, const YamlLimits& limits) {
  return readFileCapped(path, limits.max_bytes, "YAML");
}

void checkYaml(const std::string& text, const std::string& source, const YamlLimits& limits) {
  if (text.size() > limits.max_bytes) {
    throw Error(source + ": YAML file is larger than the limit of " + formatByteLimit(limits.max_bytes));
  }
  if (const void* nul = std::memchr(text.data(), '\0', text.size())) {
    const std::size_t at = static_cast<std::size_t>(static_cast<const char*>(nul) - text.data());
    std::size_t line = 1, line_start = 0;
    for (std::size_t i = 0; i < at; ++i) {
      if (text[i] == '\n') {
        ++line;
        line_start = i + 1;
      }
    }
    throw Error(source + ": NUL byte at line " + std::to_string(line) + ", column " +
                std::to_string(at - line_start + 1) + " (a YAML file is text)");
  }
  std::istringstream in(text);
  Guard guard(limits);
  try {
    YAML::Parser parser(in);
    while (parser.HandleNextDocument(guard)) {
      if (guard.documents() > 1) throw Error(source + ": more than one YAML document (a scene is one)");
    }
  } catch (const GuardFailure& f) {
    throw Error(source + ": " + f.message);
  } catch (const YAML::Exception& e) {
    throw Error(source + ": malformed YAML: " + e.what());
  }
}

}  // namespace multiarm::scene
