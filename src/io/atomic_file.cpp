#include "multiarm/io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "multiarm/core/error.hpp"

namespace multiarm::io {
namespace {

namespace fs = std::filesystem;

// The temporary being written, for the signal handler (async-signal-safe: a fixed buffer and
// unlink(2) only). One write at a time per process: the CLI writes its outputs one after another.
char g_temporary[4096] = {};
volatile std::sig_atomic_t g_temporary_set = 0;

extern "C" void removeTemporaryAndDie(int signal) {
  if (g_temporary_set) ::unlink(g_temporary);
  std::signal(signal, SIG_DFL);
  std::raise(signal);
}

/// Installs the SIGINT/SIGTERM cleanup for one temporary file; restores the previous handlers.
class TemporaryGuard {
 public:
  explicit TemporaryGuard(const std::string& tmp) {
    if (tmp.size() < sizeof g_temporary) {
      std::memcpy(g_temporary, tmp.c_str(), tmp.size() + 1);
      g_temporary_set = 1;
    }
    struct sigaction action {};
    action.sa_handler = removeTemporaryAndDie;
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGINT, &action, &old_int_);
    ::sigaction(SIGTERM, &action, &old_term_);
  }
  ~TemporaryGuard() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
    g_temporary_set = 0;
  }
  TemporaryGuard(const TemporaryGuard&) = delete;
  TemporaryGuard& operator=(const TemporaryGuard&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

std::string kindOf(const struct stat& st) {
  if (S_ISDIR(st.st_mode)) return "a directory";
  if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) return "a device node";
  if (S_ISFIFO(st.st_mode)) return "a FIFO";
  if (S_ISSOCK(st.st_mode)) return "a socket";
  return "not a regular file";
}

/// Throws when @p target exists and is not a regular file.
void requireRegularOrMissing(const std::string& target, const std::string& what) {
  struct stat st {};
  if (::stat(target.c_str(), &st) != 0) return;  // missing: it will be created
  if (!S_ISREG(st.st_mode)) {
    throw Error(what + target + ": is " + kindOf(st) + ", not a regular file; refusing to replace it");
  }
}

std::string temporaryFor(const std::string& target) { return target + ".tmp." + std::to_string(::getpid()); }

}  // namespace

std::string outputTarget(const std::string& path) {
  fs::path p(path);
  for (int hops = 0; hops < 40; ++hops) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) return p.string();
    const fs::path link = fs::read_symlink(p, ec);
    if (ec) return p.string();
    p = link.is_absolute() ? link : p.parent_path() / link;
  }
  throw Error(path + ": too many levels of symbolic links");
}

void checkOutputPath(const std::string& path, const std::string& what) {
  const std::string prefix = what.empty() ? std::string() : what + ": ";
  if (path.empty()) throw Error(prefix + "empty file name");
  const std::string target = outputTarget(path);
  requireRegularOrMissing(target, prefix);
  // Can a file be created beside the target? Try the temporary name itself (O_EXCL: never
  // touches an existing file) and remove it at once.
  const std::string tmp = temporaryFor(target);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) {
    const std::string why = std::strerror(errno);
    const fs::path folder = fs::path(target).parent_path();
    std::error_code ec;
    if (!folder.empty() && !fs::is_directory(folder, ec)) {
      throw Error(prefix + path + ": cannot write: folder '" + folder.string() + "' does not exist");
    }
    throw Error(prefix + path + ": cannot write: no file can be created in '" +
                (folder.empty() ? std::string(".") : folder.string()) + "' (" + why + ")");
  }
  ::close(fd);
  ::unlink(tmp.c_str());
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0 && ::access(target.c_str(), W_OK) != 0 && ::geteuid() != 0) {
    // rename() would still replace it, but a read-only file says "do not overwrite".
    throw Error(prefix + path + ": cannot write (the file is read-only)");
  }
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  if (path.empty()) throw Error("output file: empty file name");
  const std::string target = outputTarget(path);
  requireRegularOrMissing(target, "");
  // The temporary lives in the target's folder so that rename() never crosses file systems.
  const std::string tmp = temporaryFor(target);
  TemporaryGuard guard(tmp);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot write (" + std::strerror(errno) + ")");
    try {
      write(out);
    } catch (...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw Error(path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw Error(path + ": cannot replace (" + why + ")");
  }
}

void writeFileAtomically(const std::string& path, const std::string& contents) {
  writeFileAtomically(path, [&contents](std::ostream& out) { out << contents; });
}

std::string readFile(const std::string& path) {
  std::error_code ec;
  if (path.empty()) throw Error("empty file name");
  if (fs::is_directory(path, ec)) throw Error(path + ": is a directory, expected a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace multiarm::io
