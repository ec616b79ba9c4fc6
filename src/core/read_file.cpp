#include "multiarm/core/read_file.hpp"

#include <filesystem>
#include <fstream>
#include <system_error>

#include "multiarm/core/error.hpp"

namespace multiarm {

std::string formatByteLimit(std::size_t bytes) {
  if (bytes >= (std::size_t{1} << 20) && bytes % (std::size_t{1} << 20) == 0)
    return std::to_string(bytes >> 20) + " MiB";
  if (bytes >= (std::size_t{1} << 10) && bytes % (std::size_t{1} << 10) == 0)
    return std::to_string(bytes >> 10) + " KiB";
  return std::to_string(bytes) + " bytes";
}

std::string readFileCapped(const std::string& path, std::size_t max_bytes, const std::string& kind) {
  if (path.empty()) throw Error("the " + kind + " file path is empty");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(path + ": is a directory, not a " + kind + " file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot read " + kind + " file");
  std::string text;
  // Read in blocks up to one byte past the cap: enough to tell "too long" without reading on.
  constexpr std::size_t kBlock = std::size_t{1} << 16;
  while (in && text.size() <= max_bytes) {
    const std::size_t old = text.size();
    text.resize(old + kBlock);
    in.read(&text[old], static_cast<std::streamsize>(kBlock));
    text.resize(old + static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw Error(path + ": cannot read " + kind + " file");
  if (text.size() > max_bytes) {
    throw Error(path + ": " + kind + " file is larger than the limit of " + formatByteLimit(max_bytes));
  }
  return text;
}

}  // namespace multiarm
