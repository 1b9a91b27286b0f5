// The live page's server (`rmpkit live --serve`): HTTP for the viewer page, a WebSocket that streams the session's
// frames at the display's rate and takes the page's operator input. Boost.Beast on one thread of its own; the
// control thread only stores frames into a sequence lock and input/browser only reads the input channel
// (rmpkit/live/live_frame.hpp), so a slow, hostile or vanished client can never block the loop.
//
//   rmpkit::live::SeqLock<rmpkit::live::LiveFrame> frames;
//   rmpkit::view::WebServer server(options, page_html, frames);   // listening from here
//   live_options.frames = &frames;  rmpkit::live::runLive(config, live_options);
//   server.stop();  server.stats();
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "rmpkit/live/live_frame.hpp"

namespace rmpkit::view {

/// How to serve.
struct WebServerOptions {
  std::string address = "127.0.0.1";  ///< the address to listen on
  unsigned short port = 8080;          ///< 0: any free port (port() tells which)
  std::string token;                   ///< required in the page's and the socket's URL (?token=); empty: none
  double display_rate_hz = 30.0;       ///< frames sent per second to each page
  int input_dim = 0;                   ///< the entries an input message's "u" must have
  double max_messages_per_s = 200.0;   ///< per page; more are dropped (and counted)
  std::size_t max_message_bytes = 1024;  ///< a longer WebSocket message closes that page's socket (and is counted)
  double client_timeout_s = 5.0;       ///< a page that takes no frame (or answers no ping) this long is closed
};

/// What the server saw; every message that was not used is counted under why.
struct WebServerStats {
  std::uint64_t connections = 0;        ///< WebSocket connections accepted
  std::uint64_t rejected_token = 0;     ///< requests without the access token
  std::uint64_t http_requests = 0;      ///< pages and other HTTP requests answered
  std::uint64_t messages = 0;           ///< WebSocket messages read
  std::uint64_t accepted = 0;           ///< input messages used
  std::uint64_t malformed = 0;          ///< not the input message's JSON
  std::uint64_t wrong_dimension = 0;    ///< "u" with another number of entries than H has
  std::uint64_t non_finite = 0;         ///< a number that is NaN, Inf or out of range
  std::uint64_t too_large = 0;          ///< messages over max_message_bytes (the socket is closed)
  std::uint64_t rate_limited = 0;       ///< over max_messages_per_s
  std::uint64_t not_in_control = 0;     ///< input from a page while another one has control
  std::uint64_t frames_sent = 0;        ///< frames written to pages
  std::uint64_t frames_skipped = 0;     ///< frames not sent because that page had not taken the previous one
  std::uint64_t clients_timed_out = 0;  ///< pages closed for not reading
  /// The counts as a JSON object's text.
  std::string json() const;
};

/// Serves the page and the WebSocket from construction until stop() (or destruction).
class WebServer {
 public:
  /// Starts listening; throws Error naming the address when it cannot (in use, not an address of this machine).
  /// page: the viewer page to serve; frames: the live loop's frame (read only).
  WebServer(const WebServerOptions& options, std::string page, const live::SeqLock<live::LiveFrame>& frames);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  unsigned short port() const;   ///< the port listened on
  std::string url() const;       ///< http://ADDRESS:PORT/ with ?token= when one is required
  void stop();                   ///< closes every connection and joins the server's thread
  WebServerStats stats() const;  ///< the counts so far

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A random access token: 32 hex digits from std::random_device.
std::string randomToken();

/// Parses one input message {"type":"input","u":[...],"arm":N,"hold":B} strictly into sample (direction, dim,
/// arm_presses, hold); the other fields of sample are left. Returns "" if it is one, else why not: "malformed",
/// "wrong_dimension" or "non_finite". No allocation beyond what text holds.
std::string parseInputMessage(const std::string& text, int dim, live::BrowserInputSample& sample);

}  // namespace rmpkit::view
