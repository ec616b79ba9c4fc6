#pragma once
/// @file
/// The YAML guard: checks a scene file's text with yaml-cpp's event parser (no node tree is
/// built) before the loader expands it, so hostile input is refused with one line naming the
/// file, the key path and the line, in time and memory linear in the file's size.

#include <cstddef>
#include <string>

namespace multiarm::scene {

/// Documented caps of a YAML input (README "Input limits"). The defaults take a one-hour survey
/// scene with stations listed at 100 Hz (two robots, 6 values each: about 4.3 M numbers, 40 MB of
/// YAML) and refuse what would exhaust memory: yaml-cpp's tree takes about 200 bytes per node.
struct YamlLimits {
  std::size_t max_bytes = std::size_t{64} << 20;  ///< file size [bytes]
  std::size_t max_nodes = 6'000'000;              ///< scalars, sequences and maps, aliases counted expanded
  int max_depth = 64;                             ///< nested sequences and maps
};

/// Reads a YAML file whole, at most limits.max_bytes (nothing past the cap is read, so
/// `/dev/zero` is refused at once).
/// @throws multiarm::Error naming the path: empty path, directory, unreadable, too large.
std::string readYamlFile(const std::string& path, const YamlLimits& limits = {});

/// Checks YAML text before it is loaded: its size, a NUL byte, the syntax (yaml-cpp's message),
/// duplicate keys in a map (naming the key path and both lines; yaml-cpp would keep one silently),
/// the nesting depth and the node count (naming the key path the excess is under, so a huge value
/// under an unknown key is reported without being expanded). `source` names the file in messages.
/// @throws multiarm::Error "<source>: <what> ..." on the first problem.
void checkYaml(const std::string& text, const std::string& source, const YamlLimits& limits = {});

}  // namespace multiarm::scene
