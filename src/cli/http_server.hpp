#pragma once
// A small HTTP/1.1 server for `multiarm view`: GET and HEAD of in-memory files, on 127.0.0.1 only
// (the page is never exposed to the network), one short-lived thread per connection.

#include <map>
#include <string>

namespace multiarm::cli {

/// One file the server answers with.
struct HttpFile {
  std::string content_type;  ///< e.g. "text/html; charset=utf-8"
  std::string body;
};

/// The Content-Type of a file by its extension (.html, .js, .css, .json; text otherwise).
std::string contentType(const std::string& name);

/// The response to one raw request (request line and headers, as received): 200 with the file,
/// 404 for an unknown or malformed target (empty, `?a`, `#x`, not starting with '/'), 405 for a
/// method other than GET/HEAD, 400 without a request line, 421 when the `Host` header is not
/// 127.0.0.1:@p port or localhost:@p port (DNS rebinding: another site's page cannot read the
/// viewer). Never throws for any input: no request can end the server.
std::string httpResponse(const std::string& request, const std::map<std::string, HttpFile>& files, int port);

/// Serves @p files (by name, "/" is "index.html") on 127.0.0.1:@p port (0: any free port) and
/// prints the URL on stdout; never returns. @throws multiarm::Error when it cannot listen.
[[noreturn]] void serveHttp(int port, const std::map<std::string, HttpFile>& files);

}  // namespace multiarm::cli
