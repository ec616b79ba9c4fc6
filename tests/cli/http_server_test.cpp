// The viewer's HTTP server (issue #19, defects 4 and 21): no request ends it, and it answers only
// to Host 127.0.0.1:port or localhost:port.
#include "http_server.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "support/test_support.hpp"

namespace {

using multiarm::cli::HttpFile;
using multiarm::cli::httpResponse;

const std::map<std::string, HttpFile> kFiles{{"index.html", {"text/html", "<p>hi</p>"}}};

int status(const std::string& reply) { return std::stoi(reply.substr(9, 3)); }

TEST(HttpServer, MalformedTargetsAreAnsweredNotFatal) {
  for (const std::string& request : std::vector<std::string>{
           "GET\r\n\r\n", "GET ?a HTTP/1.1\r\nHost: 127.0.0.1:8000\r\n\r\n",
           "GET #x HTTP/1.1\r\nHost: 127.0.0.1:8000\r\n\r\n", "GET ?a\r\n\r\n", std::string("\0\0\r\n", 4), "\r\n\r\n",
           "GET x HTTP/1.1\r\nHost: 127.0.0.1:8000\r\n\r\n",
           "GET /" + std::string(100000, 'a') + " HTTP/1.1\r\nHost: localhost:8000\r\n\r\n"}) {
    std::string reply;
    ASSERT_NO_THROW(reply = httpResponse(request, kFiles, 8000)) << request;
    EXPECT_EQ(reply.rfind("HTTP/1.1 ", 0), 0u) << reply;
    EXPECT_NE(status(reply), 200) << request;
  }
  EXPECT_EQ(status(httpResponse("GET / HTTP/1.1\r\nHost: 127.0.0.1:8000\r\n\r\n", kFiles, 8000)), 200);
  EXPECT_EQ(status(httpResponse("HEAD /index.html?v=1 HTTP/1.1\r\nhost: LOCALHOST:8000\r\n\r\n", kFiles, 8000)), 200);
  EXPECT_EQ(status(httpResponse("POST / HTTP/1.1\r\nHost: 127.0.0.1:8000\r\n\r\n", kFiles, 8000)), 405);
}

TEST(HttpServer, OnlyLoopbackHostHeadersAreServed) {
  for (const std::string host : {"evil.example:8000", "127.0.0.1:8001", "127.0.0.1", "localhost", "", "0.0.0.0:8000",
                                 "localhost.evil.example:8000"}) {
    const std::string request = "GET / HTTP/1.1\r\n" + (host.empty() ? "" : "Host: " + host + "\r\n") + "\r\n";
    EXPECT_EQ(status(httpResponse(request, kFiles, 8000)), 421) << host;
  }
}

/// Sends @p request to 127.0.0.1:@p port; the reply ("" when nobody answers).
std::string sendRequest(int port, const std::string& request) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string reply;
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0) {
    ::send(fd, request.data(), request.size(), MSG_NOSIGNAL);
    ::shutdown(fd, SHUT_WR);
    char buffer[4096];
    for (ssize_t n; (n = ::recv(fd, buffer, sizeof buffer, 0)) > 0;) reply.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return reply;
}

TEST(HttpServer, TheViewServerSurvivesRawMalformedRequests) {
  int out[2];
  ASSERT_EQ(::pipe(out), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::dup2(out[1], 1);
    ::close(out[0]);
    const std::string scene = multiarm::test::sourcePath("environments/sand_pool.yaml");
    ::execl(MULTIARM_CLI_PATH, "multiarm", "view", scene.c_str(), "--port", "0", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(out[1]);
  FILE* in = ::fdopen(out[0], "r");
  char line[256] = {};
  ASSERT_NE(std::fgets(line, sizeof line, in), nullptr);  // "multiarm view: serving http://127.0.0.1:P/ ..."
  const std::string banner(line);
  const std::size_t colon = banner.find("127.0.0.1:");
  ASSERT_NE(colon, std::string::npos) << banner;
  const int port = std::stoi(banner.substr(colon + 10));
  const std::string host = "Host: 127.0.0.1:" + std::to_string(port) + "\r\n";
  for (const std::string& raw : std::vector<std::string>{
           std::string("GET\r\n\r\n"), std::string("GET ?a\r\n\r\n"), std::string("GET #x\r\n\r\n"),
           "GET ?a HTTP/1.1\r\n" + host + "\r\n", std::string("\r\n\r\n"), std::string("")}) {
    sendRequest(port, raw);
  }
  const std::string ok = sendRequest(port, "GET / HTTP/1.1\r\n" + host + "\r\n");
  EXPECT_EQ(ok.rfind("HTTP/1.1 200", 0), 0u) << ok.substr(0, 80);
  const std::string foreign = sendRequest(port, "GET / HTTP/1.1\r\nHost: attacker.example\r\n\r\n");
  EXPECT_EQ(foreign.rfind("HTTP/1.1 421", 0), 0u) << foreign.substr(0, 80);
  int wstatus = 0;
  EXPECT_EQ(::waitpid(pid, &wstatus, WNOHANG), 0) << "the server ended";
  ::kill(pid, SIGTERM);
  ::waitpid(pid, &wstatus, 0);
  std::fclose(in);
}

}  // namespace
