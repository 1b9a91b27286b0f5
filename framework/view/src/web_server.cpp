#include "rmpkit/view/web_server.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <thread>
#include <vector>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "rmpkit/errors.hpp"
#include "rmpkit/experiments/json.hpp"
#include "rmpkit/live/device_input.hpp"
#include "rmpkit/live/safety.hpp"

namespace rmpkit::view {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

/// A strict reader of the one message the page sends; any other shape is "malformed".
class InputMessageReader {
 public:
  InputMessageReader(const std::string& text, int dim) : s_(text), dim_(dim) {}

  std::string read(live::BrowserInputSample& sample) {
    bool seen_type = false, seen_u = false, seen_arm = false, seen_hold = false;
    double u[live::BrowserInputSample::kMaxDim] = {};
    int count = 0;
    double arm = 0.0;
    bool hold = false, non_finite = false;
    space();
    if (!take('{')) return "malformed";
    for (bool first = true;; first = false) {
      space();
      if (take('}')) {
        if (first) return "malformed";
        break;
      }
      if (!first && !(take(',') && (space(), true))) return "malformed";
      std::string key;
      if (!string(key) || (space(), !take(':'))) return "malformed";
      space();
      if (key == "type" && !seen_type) {
        std::string type;
        if (!string(type) || type != "input") return "malformed";
        seen_type = true;
      } else if (key == "u" && !seen_u) {
        if (!numbers(u, count, non_finite)) return "malformed";
        seen_u = true;
      } else if (key == "arm" && !seen_arm) {
        bool arm_finite = true;
        if (!number(arm, arm_finite)) return "malformed";
        if (!arm_finite || arm < 0 || arm > 9007199254740992.0 || arm != std::floor(arm)) return "malformed";
        seen_arm = true;
      } else if (key == "hold" && !seen_hold) {
        if (literal("true")) hold = true;
        else if (literal("false")) hold = false;
        else return "malformed";
        seen_hold = true;
      } else {
        return "malformed";  // an unknown or repeated key
      }
    }
    space();
    if (i_ != s_.size() || !seen_type || !seen_u) return "malformed";
    if (count != dim_) return "wrong_dimension";
    if (non_finite) return "non_finite";
    for (int k = 0; k < count; ++k) sample.direction[k] = u[k];
    sample.dim = count;
    if (seen_arm) sample.arm_presses = static_cast<std::uint64_t>(arm);
    if (seen_hold) sample.hold = hold;
    return "";
  }

 private:
  void space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }
  bool take(char c) {
    if (i_ < s_.size() && s_[i_] == c) return ++i_, true;
    return false;
  }
  bool literal(const char* word) {
    const std::size_t n = std::char_traits<char>::length(word);
    if (s_.compare(i_, n, word) != 0) return false;
    i_ += n;
    return true;
  }
  /// A plain string (no escapes are needed by the page's keys and values; one is malformed).
  bool string(std::string& out) {
    if (!take('"')) return false;
    const std::size_t end = s_.find('"', i_);
    if (end == std::string::npos || end - i_ > 16) return false;
    out = s_.substr(i_, end - i_);
    if (out.find('\\') != std::string::npos) return false;
    i_ = end + 1;
    return true;
  }
  /// A JSON number; NaN, Infinity, null and overflow set finite = false (the message is then refused as non-finite).
  bool number(double& value, bool& finite) {
    if (literal("null") || literal("NaN") || literal("Infinity") || literal("-Infinity")) return finite = false, true;
    const std::size_t start = i_;
    if (i_ < s_.size() && s_[i_] == '-') ++i_;
    std::size_t digits = 0;
    while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_, ++digits;
    if (digits == 0) return false;
    if (i_ < s_.size() && s_[i_] == '.') {
      ++i_;
      std::size_t fraction = 0;
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_, ++fraction;
      if (fraction == 0) return false;
    }
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_;
      if (i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-')) ++i_;
      std::size_t exponent = 0;
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_, ++exponent;
      if (exponent == 0) return false;
    }
    value = std::strtod(s_.substr(start, i_ - start).c_str(), nullptr);
    if (!std::isfinite(value)) finite = false;
    return true;
  }
  /// An array of at most kMaxDim numbers, each in [-1, 1] (else non_finite is set).
  bool numbers(double* out, int& count, bool& non_finite) {
    if (!take('[')) return false;
    space();
    if (take(']')) return true;
    for (;;) {
      space();
      double value = 0.0;
      bool finite = true;
      if (!number(value, finite)) return false;
      if (!finite || !(std::abs(value) <= 1.0)) non_finite = true;
      if (count < live::BrowserInputSample::kMaxDim) out[count] = value;
      ++count;
      if (count > 64) return false;
      space();
      if (take(']')) return true;
      if (!take(',')) return false;
    }
  }

  const std::string& s_;
  std::size_t i_ = 0;
  int dim_;
};

/// The counts, updated on the server's thread and read from others.
struct Counters {
  std::atomic<std::uint64_t> connections{0}, rejected_token{0}, http_requests{0}, messages{0}, accepted{0}, malformed{0},
      wrong_dimension{0}, non_finite{0}, too_large{0}, rate_limited{0}, not_in_control{0}, frames_sent{0},
      frames_skipped{0}, clients_timed_out{0};
};

void bump(std::atomic<std::uint64_t>& counter) { counter.fetch_add(1, std::memory_order_relaxed); }

/// "?token=..." of a request target, or "".
std::string tokenOf(beast::string_view target) {
  const std::string t(target);
  const std::size_t at = t.find("token=");
  if (at == std::string::npos || (at > 0 && t[at - 1] != '?' && t[at - 1] != '&')) return "";
  const std::size_t end = t.find('&', at);
  return t.substr(at + 6, end == std::string::npos ? std::string::npos : end - at - 6);
}

std::string pathOf(beast::string_view target) {
  const std::string t(target);
  return t.substr(0, t.find('?'));
}

/// The frame as the page reads it (web/src/live.js).
std::string frameJson(const live::LiveFrame& f) {
  std::string out;
  out.reserve(256 + 24 * static_cast<std::size_t>(f.nq + 2 * f.missions + f.nu));
  char number[40];
  auto put = [&](double v) {
    if (!std::isfinite(v)) return void(out += "null");
    std::snprintf(number, sizeof number, "%.7g", v);
    out += number;
  };
  auto array = [&](const char* key, const double* values, int n) {
    out += ",\"";
    out += key;
    out += "\":[";
    for (int i = 0; i < n; ++i) {
      if (i > 0) out += ',';
      put(values[i]);
    }
    out += ']';
  };
  out += "{\"type\":\"frame\",\"tick\":" + std::to_string(f.tick) + ",\"t\":";
  put(f.t);
  array("q", f.q, f.nq);
  array("w", f.w, f.missions);
  array("P", f.P, f.missions);
  array("u", f.u, f.nu);
  out += ",\"clearance\":";
  put(f.clearance);
  if (f.has_witness) array("witness", f.witness, 6);
  out += std::string(",\"safe\":") + (f.safe ? "true" : "false");
  out += std::string(",\"waiting_for_arm\":") + (f.waiting_for_arm ? "true" : "false");
  out += ",\"cause\":\"" + std::string(live::safetyCauseName(static_cast<live::SafetyCause>(f.cause))) + "\"}";
  return out;
}

struct Server;

/// One page's WebSocket: reads its input messages, takes frames from the server's timer.
class SocketSession : public std::enable_shared_from_this<SocketSession> {
 public:
  SocketSession(tcp::socket socket, Server& server) : ws_(std::move(socket)), server_(server) {}
  void start(http::request<http::string_body> request);
  /// Sends text unless the previous frame is still being written (then counted as skipped).
  void offer(const std::shared_ptr<const std::string>& text);
  void close();
  bool open() const { return open_; }

 private:
  void read();
  void onRead(beast::error_code error, std::size_t bytes);
  void handle(const std::string& text);
  bool withinRate();

  websocket::stream<beast::tcp_stream> ws_;
  Server& server_;
  beast::flat_buffer buffer_;
  std::shared_ptr<const std::string> writing_;
  std::chrono::steady_clock::time_point write_started_{};
  double allowance_ = 0.0;
  std::chrono::steady_clock::time_point last_message_{};
  bool open_ = false;
  friend struct Server;
};

/// The listener, the HTTP requests, the frame timer and the pages, all on one thread.
struct Server {
  Server(const WebServerOptions& o, std::string p, const live::SeqLock<live::LiveFrame>& f)
      : options(o), page(std::move(p)), frames(f), acceptor(io), timer(io) {}

  void accept();
  void onHttp(const std::shared_ptr<beast::tcp_stream>& stream, const std::shared_ptr<beast::flat_buffer>& buffer,
              const std::shared_ptr<http::request_parser<http::string_body>>& parser, beast::error_code error);
  void tick();
  bool tokenOk(beast::string_view target) const { return options.token.empty() || tokenOf(target) == options.token; }
  void released(SocketSession* session);

  WebServerOptions options;
  std::string page;
  const live::SeqLock<live::LiveFrame>& frames;
  net::io_context io;
  tcp::acceptor acceptor;
  net::steady_timer timer;
  std::vector<std::weak_ptr<SocketSession>> sessions;
  SocketSession* in_control = nullptr;  // the page whose input is used; the first to send one
  Counters counters;
  live::BrowserInputSample sample;      // the latest accepted input (server thread only)
  std::thread thread;
};

void SocketSession::start(http::request<http::string_body> request) {
  ws_.set_option(websocket::stream_base::timeout{std::chrono::seconds(5),
                                                 std::chrono::milliseconds(static_cast<long>(server_.options.client_timeout_s * 1000)),
                                                 true});
  ws_.read_message_max(server_.options.max_message_bytes);
  allowance_ = server_.options.max_messages_per_s;
  last_message_ = std::chrono::steady_clock::now();
  ws_.async_accept(request, [self = shared_from_this()](beast::error_code error) {
    if (error) return;
    self->open_ = true;
    bump(self->server_.counters.connections);
    self->read();
  });
}

void SocketSession::read() {
  ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code error, std::size_t bytes) { self->onRead(error, bytes); });
}

void SocketSession::onRead(beast::error_code error, std::size_t) {
  if (error) {
    if (error == websocket::error::message_too_big) bump(server_.counters.too_large);
    if (error == beast::error::timeout) bump(server_.counters.clients_timed_out);  // no pong, nothing read
    close();
    return;
  }
  bump(server_.counters.messages);
  const std::string text = beast::buffers_to_string(buffer_.data());
  buffer_.consume(buffer_.size());
  handle(text);
  read();
}

/// A token bucket: max_messages_per_s, with a burst of one second's worth.
bool SocketSession::withinRate() {
  const auto now = std::chrono::steady_clock::now();
  const double rate = server_.options.max_messages_per_s;
  allowance_ = std::min(rate, allowance_ + std::chrono::duration<double>(now - last_message_).count() * rate);
  last_message_ = now;
  if (allowance_ < 1.0) return false;
  allowance_ -= 1.0;
  return true;
}

void SocketSession::handle(const std::string& text) {
  Counters& c = server_.counters;
  if (!withinRate()) return bump(c.rate_limited);
  live::BrowserInputSample sample = server_.sample;
  const std::string why = parseInputMessage(text, server_.options.input_dim, sample);
  if (why == "malformed") return bump(c.malformed);
  if (why == "wrong_dimension") return bump(c.wrong_dimension);
  if (why == "non_finite") return bump(c.non_finite);
  if (server_.in_control != nullptr && server_.in_control != this) return bump(c.not_in_control);
  server_.in_control = this;
  sample.connected = true;
  sample.stamp_ns = live::monotonicNanoseconds();
  server_.sample = sample;
  live::browserInputChannel().store(sample);
  bump(c.accepted);
}

void SocketSession::offer(const std::shared_ptr<const std::string>& text) {
  if (!open_) return;
  if (writing_) {
    bump(server_.counters.frames_skipped);
    const double waiting = std::chrono::duration<double>(std::chrono::steady_clock::now() - write_started_).count();
    if (waiting > server_.options.client_timeout_s) {
      bump(server_.counters.clients_timed_out);
      close();
    }
    return;
  }
  writing_ = text;
  write_started_ = std::chrono::steady_clock::now();
  ws_.text(true);
  ws_.async_write(net::buffer(*writing_), [self = shared_from_this()](beast::error_code error, std::size_t) {
    self->writing_.reset();
    if (error) return self->close();
    bump(self->server_.counters.frames_sent);
  });
}

void SocketSession::close() {
  if (open_) server_.released(this);
  open_ = false;
  beast::error_code ignored;
  beast::get_lowest_layer(ws_).socket().close(ignored);
}

void Server::released(SocketSession* session) {
  if (in_control != session) return;
  in_control = nullptr;
  sample.connected = false;
  sample.stamp_ns = live::monotonicNanoseconds();
  for (double& d : sample.direction) d = 0.0;
  live::browserInputChannel().store(sample);
}

void Server::accept() {
  acceptor.async_accept([this](beast::error_code error, tcp::socket socket) {
    if (error) return;  // closed by stop()
    auto stream = std::make_shared<beast::tcp_stream>(std::move(socket));
    auto buffer = std::make_shared<beast::flat_buffer>();
    auto parser = std::make_shared<http::request_parser<http::string_body>>();
    parser->header_limit(8192);
    parser->body_limit(1024);
    stream->expires_after(std::chrono::seconds(10));
    http::async_read(*stream, *buffer, *parser, [this, stream, buffer, parser](beast::error_code e, std::size_t) {
      onHttp(stream, buffer, parser, e);
    });
    accept();
  });
}

void Server::onHttp(const std::shared_ptr<beast::tcp_stream>& stream, const std::shared_ptr<beast::flat_buffer>&,
                    const std::shared_ptr<http::request_parser<http::string_body>>& parser, beast::error_code error) {
  if (error) return;
  http::request<http::string_body> request = parser->release();
  bump(counters.http_requests);
  const std::string path = pathOf(request.target());
  if (!tokenOk(request.target())) {
    bump(counters.rejected_token);
  } else if (websocket::is_upgrade(request) && path == "/ws") {
    stream->expires_never();
    auto session = std::make_shared<SocketSession>(stream->release_socket(), *this);
    sessions.push_back(session);
    session->start(std::move(request));
    return;
  }
  auto response = std::make_shared<http::response<http::string_body>>();
  response->version(request.version());
  response->keep_alive(false);
  response->set(http::field::server, "rmpkit");
  response->set(http::field::cache_control, "no-store");
  if (!tokenOk(request.target())) {
    response->result(http::status::forbidden);
    response->set(http::field::content_type, "text/plain");
    response->body() = "rmpkit live: this page needs the access token rmpkit printed (its URL ends in ?token=...)\n";
  } else if (path == "/favicon.ico") {
    response->result(http::status::no_content);  // none: the browser asks on its own
  } else if (request.method() == http::verb::get && (path == "/" || path == "/index.html")) {
    response->result(http::status::ok);
    response->set(http::field::content_type, "text/html; charset=utf-8");
    response->body() = page;
  } else {
    response->result(http::status::not_found);
    response->set(http::field::content_type, "text/plain");
    response->body() = "rmpkit live: no such page; the session is at /\n";
  }
  response->prepare_payload();
  http::async_write(*stream, *response, [stream, response](beast::error_code, std::size_t) {
    beast::error_code ignored;
    stream->socket().shutdown(tcp::socket::shutdown_send, ignored);
  });
}

void Server::tick() {
  live::LiveFrame frame;
  if (frames.load(frame) && frame.tick >= 0) {
    const auto text = std::make_shared<const std::string>(frameJson(frame));
    for (auto& weak : sessions)
      if (auto session = weak.lock()) session->offer(text);
  }
  sessions.erase(std::remove_if(sessions.begin(), sessions.end(),
                                [](const std::weak_ptr<SocketSession>& w) {
                                  const auto s = w.lock();
                                  return !s;
                                }),
                 sessions.end());
  timer.expires_after(std::chrono::microseconds(static_cast<long>(1e6 / options.display_rate_hz)));
  timer.async_wait([this](beast::error_code error) {
    if (!error) tick();
  });
}

}  // namespace

std::string parseInputMessage(const std::string& text, int dim, live::BrowserInputSample& sample) {
  return InputMessageReader(text, dim).read(sample);
}

std::string randomToken() {
  std::random_device device;
  std::string token;
  char digit[3];
  for (int i = 0; i < 16; ++i) {
    std::snprintf(digit, sizeof digit, "%02x", static_cast<unsigned>(device() & 0xffu));
    token += digit;
  }
  return token;
}

std::string WebServerStats::json() const {
  JsonWriter json;
  json.beginObject();
  const std::pair<const char*, std::uint64_t> entries[] = {
      {"connections", connections}, {"rejected_token", rejected_token}, {"http_requests", http_requests},
      {"messages", messages}, {"accepted", accepted}, {"malformed", malformed}, {"wrong_dimension", wrong_dimension},
      {"non_finite", non_finite}, {"too_large", too_large}, {"rate_limited", rate_limited},
      {"not_in_control", not_in_control}, {"frames_sent", frames_sent}, {"frames_skipped", frames_skipped},
      {"clients_timed_out", clients_timed_out}};
  for (const auto& [key, value] : entries) json.key(key).value(static_cast<unsigned long long>(value));
  json.endObject();
  return json.text();
}

struct WebServer::Impl {
  std::unique_ptr<Server> server;
  bool stopped = false;
};

WebServer::WebServer(const WebServerOptions& options, std::string page, const live::SeqLock<live::LiveFrame>& frames)
    : impl_(std::make_unique<Impl>()) {
  impl_->server = std::make_unique<Server>(options, std::move(page), frames);
  Server& s = *impl_->server;
  const std::string where = options.address + ":" + std::to_string(options.port);
  beast::error_code error;
  const auto address = net::ip::make_address(options.address, error);
  if (error) throw Error("--serve: error: '" + options.address + "' is not an IP address (e.g. 127.0.0.1 or 0.0.0.0)");
  const tcp::endpoint endpoint(address, options.port);
  s.acceptor.open(endpoint.protocol(), error);
  if (!error) s.acceptor.set_option(net::socket_base::reuse_address(true), error);
  if (!error) s.acceptor.bind(endpoint, error);
  if (!error) s.acceptor.listen(net::socket_base::max_listen_connections, error);
  if (error) throw Error("--serve: error: cannot listen on " + where + ": " + error.message());
  live::BrowserInputSample none;
  live::browserInputChannel().store(none);
  live::browserPageServed().store(true);
  s.accept();
  s.tick();
  s.thread = std::thread([&s] { s.io.run(); });
}

WebServer::~WebServer() { stop(); }

unsigned short WebServer::port() const { return impl_->server->acceptor.local_endpoint().port(); }

std::string WebServer::url() const {
  const Server& s = *impl_->server;
  std::string host = s.options.address == "0.0.0.0" ? "127.0.0.1" : s.options.address;
  if (host.find(':') != std::string::npos) host = "[" + host + "]";
  return "http://" + host + ":" + std::to_string(s.acceptor.local_endpoint().port()) + "/" +
         (s.options.token.empty() ? "" : "?token=" + s.options.token);
}

void WebServer::stop() {
  if (impl_->stopped) return;
  impl_->stopped = true;
  Server& s = *impl_->server;
  net::post(s.io, [&s] {
    beast::error_code ignored;
    s.acceptor.close(ignored);
    s.timer.cancel();
    for (auto& weak : s.sessions)
      if (auto session = weak.lock()) session->close();
  });
  // The posted handler runs before the loop ends: stop() after a short grace lets the closes go out.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  s.io.stop();
  if (s.thread.joinable()) s.thread.join();
  live::browserPageServed().store(false);
  live::BrowserInputSample none;
  live::browserInputChannel().store(none);
}

WebServerStats WebServer::stats() const {
  const Counters& c = impl_->server->counters;
  WebServerStats s;
  s.connections = c.connections;
  s.rejected_token = c.rejected_token;
  s.http_requests = c.http_requests;
  s.messages = c.messages;
  s.accepted = c.accepted;
  s.malformed = c.malformed;
  s.wrong_dimension = c.wrong_dimension;
  s.non_finite = c.non_finite;
  s.too_large = c.too_large;
  s.rate_limited = c.rate_limited;
  s.not_in_control = c.not_in_control;
  s.frames_sent = c.frames_sent;
  s.frames_skipped = c.frames_skipped;
  s.clients_timed_out = c.clients_timed_out;
  return s;
}

}  // namespace rmpkit::view
