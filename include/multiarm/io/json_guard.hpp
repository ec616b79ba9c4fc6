#pragma once
/// @file
/// The JSON guard: reads a JSON input (a trajectory to check, a plan) under documented caps,
/// checking it first with nlohmann's SAX interface (no DOM is built), so a hostile file is refused
/// with one line naming the file and the place. No message ever contains the document itself.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

namespace multiarm::io {

/// Documented caps of a JSON input (README "Input limits"). The size takes a one-hour plan written
/// at --dt 0.01 (360 001 samples of two 6-joint robots); the depth is far above any multiarm
/// document (a trajectory is 5 levels deep) and far below what a recursive walk could not take.
struct JsonLimits {
  std::size_t max_bytes = std::size_t{1} << 30;  ///< file size [bytes]
  int max_depth = 64;                            ///< nested arrays and objects
};

/// Reads a JSON file whole, at most limits.max_bytes (nothing past the cap is read).
/// @throws multiarm::Error naming the path: empty path, directory, unreadable, too large.
std::string readJsonFile(const std::string& path, const JsonLimits& limits = {});

/// Checks JSON text without building it: size, syntax (nlohmann's message, cut short, with the
/// line and column), nesting depth and duplicate keys in an object (JSON parsers keep one of them
/// silently), each naming the key path. `source` names the file in messages.
/// @throws multiarm::Error "<source>: <what> ..." on the first problem.
void checkJson(const std::string& text, const std::string& source, const JsonLimits& limits = {});

/// checkJson(), then the parsed document.
nlohmann::json parseJson(const std::string& text, const std::string& source, const JsonLimits& limits = {});

/// readJsonFile() then parseJson(): the one call a reader of a JSON input file needs.
nlohmann::json readAndParseJson(const std::string& path, const JsonLimits& limits = {});

/// A value shown in a message, never longer than about max_chars: scalars as JSON (strings cut
/// short), arrays and objects by their size ("an array of 3 elements"), never dumped.
std::string shownJson(const nlohmann::json& value, std::size_t max_chars = 40);

}  // namespace multiarm::io
