#include "http_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <thread>

#include "multiarm/core/error.hpp"

namespace multiarm::cli {
namespace {

constexpr std::size_t kMaxRequestBytes = 64 * 1024;
constexpr int kReceiveTimeoutSeconds = 10;

void sendAll(int fd, const std::string& bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) {
      if (n < 0 && errno == EINTR) continue;
      return;  // the browser went away; nothing to do for this connection
    }
    sent += static_cast<std::size_t>(n);
  }
}

std::string response(int status, const std::string& reason, const std::string& type, const std::string& body,
                     bool head) {
  std::ostringstream h;
  h << "HTTP/1.1 " << status << ' ' << reason << "\r\n"
    << "Content-Type: " << type << "\r\n"
    << "Content-Length: " << body.size() << "\r\n"
    << "Cache-Control: no-store\r\n"
    << "X-Content-Type-Options: nosniff\r\n"
    << "Connection: close\r\n\r\n";
  return head ? h.str() : h.str() + body;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// The value of the (first) Host header of @p request, trimmed; empty when there is none.
std::string hostHeader(const std::string& request) {
  std::size_t at = request.find("\r\n");
  while (at != std::string::npos && at + 2 < request.size()) {
    const std::size_t begin = at + 2;
    const std::size_t end = request.find("\r\n", begin);
    const std::string line = request.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    if (line.empty()) break;  // end of the headers
    const std::size_t colon = line.find(':');
    if (colon != std::string::npos && lower(line.substr(0, colon)) == "host") {
      std::string value = line.substr(colon + 1);
      const std::size_t first = value.find_first_not_of(" \t");
      const std::size_t last = value.find_last_not_of(" \t");
      return first == std::string::npos ? std::string() : value.substr(first, last - first + 1);
    }
    at = end;
  }
  return {};
}

void serveConnection(int fd, const std::map<std::string, HttpFile>* files, int port) {
  try {
    timeval timeout{kReceiveTimeoutSeconds, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    std::string request;
    char buffer[4096];
    while (request.find("\r\n\r\n") == std::string::npos && request.size() < kMaxRequestBytes) {
      const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      request.append(buffer, static_cast<std::size_t>(n));
    }
    if (!request.empty()) sendAll(fd, httpResponse(request, *files, port));
  } catch (...) {
    // A connection's failure (out of memory building a reply) ends that connection only.
  }
  ::close(fd);
}

}  // namespace

std::string httpResponse(const std::string& request, const std::map<std::string, HttpFile>& files, int port) {
  try {
    std::istringstream line(request.substr(0, request.find("\r\n")));
    std::string method, target, version;
    line >> method >> target >> version;
    if (method.empty()) return response(400, "Bad Request", "text/plain", "no request line\n", false);
    const bool head = method == "HEAD";
    if (method != "GET" && !head)
      return response(405, "Method Not Allowed", "text/plain", "only GET and HEAD\n", false);
    const std::string host = lower(hostHeader(request)), p = std::to_string(port);
    if (host != "127.0.0.1:" + p && host != "localhost:" + p) {
      return response(421, "Misdirected Request", "text/plain",
                      "this viewer answers only to Host 127.0.0.1:" + p + " or localhost:" + p + "\n", head);
    }
    std::string path = target.substr(0, target.find_first_of("?#"));
    if (path == "/") path = "/index.html";
    if (path.size() < 2 || path[0] != '/') {
      return response(404, "Not Found", "text/plain", "not found\n", head);
    }
    const auto it = files.find(path.substr(1));
    if (it == files.end()) return response(404, "Not Found", "text/plain", "not found: " + path + "\n", head);
    return response(200, "OK", it->second.content_type, it->second.body, head);
  } catch (const std::exception&) {
    return response(400, "Bad Request", "text/plain", "bad request\n", false);
  }
}

std::string contentType(const std::string& name) {
  const std::string ext = std::filesystem::path(name).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  return "text/plain; charset=utf-8";
}

[[noreturn]] void serveHttp(int port, const std::map<std::string, HttpFile>& files) {
  const int listener = ::socket(AF_INET, SOCK_STREAM, 0);
  if (listener < 0) throw Error(std::string("cannot open a socket: ") + std::strerror(errno));
  const int yes = 1;
  ::setsockopt(listener, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);  // 127.0.0.1 only: the page is never exposed
  if (::bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    const std::string why = std::strerror(errno);
    ::close(listener);
    throw Error("--port " + std::to_string(port) + ": cannot listen on 127.0.0.1:" + std::to_string(port) + ": " + why);
  }
  if (::listen(listener, 64) != 0) throw Error(std::string("cannot listen: ") + std::strerror(errno));
  socklen_t length = sizeof address;
  ::getsockname(listener, reinterpret_cast<sockaddr*>(&address), &length);
  const int bound_port = ntohs(address.sin_port);
  std::cout << "multiarm view: serving http://127.0.0.1:" << bound_port << "/ (Ctrl-C to stop)" << std::endl;
  for (;;) {
    const int fd = ::accept(listener, nullptr, nullptr);
    if (fd < 0) {
      // Out of descriptors or memory: wait for connections to close; never end the server.
      if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM) ::usleep(10000);
      if (errno == EBADF || errno == EINVAL || errno == ENOTSOCK) {
        throw Error(std::string("accept failed: ") + std::strerror(errno));
      }
      continue;
    }
    // One short-lived thread per connection, so a browser's idle pre-connection cannot stall the
    // others; the files are immutable, so the threads share them read-only.
    try {
      std::thread(serveConnection, fd, &files, bound_port).detach();
    } catch (const std::exception&) {
      ::close(fd);  // no thread to be had: drop this connection, keep serving
    }
  }
}

}  // namespace multiarm::cli
