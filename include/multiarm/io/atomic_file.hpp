#pragma once
/// @file
/// Writing output files whole: a reader never sees a half-written plan or table, a signal never
/// leaves a temporary behind, and nothing but a regular file (or a symlink to one) is replaced.

#include <functional>
#include <ostream>
#include <string>

namespace multiarm::io {

/// The file a write to @p path lands in: @p path with its symlinks followed (a dangling symlink's
/// target too), so that writing through a link replaces the target and keeps the link.
/// @throws multiarm::Error naming the path on a symlink loop.
std::string outputTarget(const std::string& path);

/// Checks, without touching any file, that @p path can be written by writeFileAtomically():
/// a non-empty name whose target (outputTarget) is missing or a regular file, in an existing folder
/// where a temporary file can be created (one is created and removed at once).
/// @param what the option or role that names the file in messages ("--out").
/// @throws multiarm::Error naming @p what, the path and the reason (a directory, a device node or
///         FIFO, a missing folder, a read-only or pseudo file system).
void checkOutputPath(const std::string& path, const std::string& what);

/// Writes @p contents to a temporary file `TARGET.tmp.PID` beside the target of @p path
/// (outputTarget), then renames it over the target (rename is atomic on POSIX file systems).
/// SIGINT and SIGTERM during the write remove the temporary before the process ends.
/// @throws multiarm::Error naming the path on failure, or when the target exists and is not a
///         regular file (device nodes, FIFOs, directories are never replaced).
void writeFileAtomically(const std::string& path, const std::string& contents);

/// writeFileAtomically() with the contents streamed by @p write into the temporary file.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

/// The whole contents of a file. @throws multiarm::Error naming the path when it cannot be read.
std::string readFile(const std::string& path);

}  // namespace multiarm::io
