// libFuzzer target: the view server's request handling (cli::httpResponse, src/cli/http_server),
// what every connection of `multiarm view` goes through. It must answer every input with an HTTP
// status line and never throw (issue #19, defect 4: one request ended the server): an escaping
// exception or a response that is not HTTP is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>

#include "http_server.hpp"

namespace {

const std::map<std::string, multiarm::cli::HttpFile>& files() {
  static const std::map<std::string, multiarm::cli::HttpFile> f = {
      {"index.html", {"text/html; charset=utf-8", "<html></html>"}},
      {"plan.json", {"application/json", "{}"}},
      {"scene.json", {"application/json", "{\"name\": \"sand_pool\"}"}},
  };
  return f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string request(reinterpret_cast<const char*>(data), size);
  const std::string response = multiarm::cli::httpResponse(request, files(), 8000);
  if (response.rfind("HTTP/1.1 ", 0) != 0) std::abort();
  return 0;
}
