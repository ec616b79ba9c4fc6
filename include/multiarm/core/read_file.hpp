#pragma once
/// @file
/// Reading an input file whole, with a size cap: a loader must not read `/dev/zero` for ever,
/// nor take a directory for an empty document.

#include <cstddef>
#include <string>

namespace multiarm {

/// Reads the file at `path` whole (binary), at most `max_bytes` bytes.
/// `kind` names the file in messages ("scene", "URDF", "trajectory").
/// @throws multiarm::Error naming the path when it is empty, a directory, unreadable, or longer
///         than max_bytes (the limit is named; nothing past it is read, so a device that never
///         ends is refused too).
std::string readFileCapped(const std::string& path, std::size_t max_bytes, const std::string& kind);

/// "64 MiB" / "512 KiB" / "100 bytes": a byte limit for messages and docs.
std::string formatByteLimit(std::size_t bytes);

}  // namespace multiarm
