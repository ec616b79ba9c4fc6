#pragma once
/// @file
/// The YAML guard: checks a scene file's text with yaml-cpp's event parser (no node tree is
/// built) before the loader expands it, so hostile input is refused with one line naming the
/// file, the key path and the line, in time and memory linear in the file's size.

#include <cstddef>
#include <string>

namespace multiarm::scene {

/// Documented caps of a YAML input (README "Input limits"). yaml-cpp's tree takes about 475 bytes
/// and 2-5 us per node (measured: 1 M scalars, 464 MB), so the node cap bounds a load to about
/// 1 GB; a one-hour survey scene needs a few thousand nodes (its lines), and even one listing
/// every station of a 1 Hz stop-and-go survey of two robots (7 200 stations of 6 values) needs
/// fewer than 60 000. The byte cap leaves room for comments; the depth is far above any scene's 6.
struct YamlLimits {
  std::size_t max_bytes = std::size_t{32} << 20;  ///< file size [bytes]
  std::size_t max_nodes = 2'000'000;              ///< scalars, sequences and maps, aliases counted expanded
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
