#pragma once
/// @file
/// Writing output files whole: a reader never sees a half-written plan or table.

#include <string>

namespace multiarm::io {

/// Writes @p contents to a temporary file beside @p path, then renames it over @p path
/// (rename is atomic on POSIX file systems). @throws multiarm::Error naming the path on failure.
void writeFileAtomically(const std::string& path, const std::string& contents);

/// The whole contents of a file. @throws multiarm::Error naming the path when it cannot be read.
std::string readFile(const std::string& path);

}  // namespace multiarm::io
