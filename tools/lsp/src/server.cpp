// JSON-RPC over Content-Length framing, the LSP lifecycle and the dispatch to features.cpp.
#include "mien/lsp/server.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <deque>
#include <map>
#include <set>

#include <fmt/format.h>

#include "lsp_features.h"
#include "mien/base/json_sax.h"

namespace mien::lsp {

namespace {

// JSON-RPC and LSP error codes.
enum ErrorCode {
  kParseError = -32700,
  kInvalidRequest = -32600,
  kMethodNotFound = -32601,
  kInvalidParams = -32602,
  kInternalError = -32603,
  kServerNotInitialized = -32002,
  kRequestCancelled = -32800,
};

// A message as the framing delivered it: a parsed body, or why there is none.
struct Incoming {
  json body;
  int error = 0;  // Non-zero: answer this error (id null) instead.
  std::string error_message;
};

// A request's params were not what the method needs.
struct BadParams {
  std::string message;
};
// The method is not one the server knows.
struct UnknownMethod {};

const json& Need(const json& object, const char* key) {
  if (!object.is_object() || !object.contains(key)) throw BadParams{fmt::format("'{}' is missing", key)};
  return object[key];
}

Position ToPosition(const json& p) {
  const json& line = Need(p, "line");
  const json& character = Need(p, "character");
  if (!line.is_number_integer() || !character.is_number_integer()) throw BadParams{"a position needs integers"};
  Position out;
  out.line = static_cast<int>(std::clamp<int64_t>(line.get<int64_t>(), 0, 1 << 30));
  out.character = static_cast<int>(std::clamp<int64_t>(character.get<int64_t>(), 0, 1 << 30));
  return out;
}

std::string DefaultExplainDir() {
  const char* cache = std::getenv("XDG_CACHE_HOME");
  if (cache && *cache) return std::string(cache) + "/mien/explain";
  const char* home = std::getenv("HOME");
  if (home && *home) return std::string(home) + "/.cache/mien/explain";
  return "";
}

}  // namespace

struct Server::Impl {
  FeatureContext ctx;
  std::string in;   // Bytes not yet framed.
  size_t skip = 0;  // Bytes of a refused body still to drop.
  std::deque<Incoming> queue;
  std::string out;
  bool initialized = false, shut_down = false, exited = false;
  std::map<std::string, Document> documents;

  void Frame() {
    while (true) {
      if (skip > 0) {
        size_t n = std::min(skip, in.size());
        in.erase(0, n);
        skip -= n;
        if (skip > 0) return;
      }
      size_t header_end = in.find("\r\n\r\n");
      if (header_end == std::string::npos) {
        // No header yet. Anything longer than a header can be is noise: keep only its tail,
        // which may hold the start of the next header.
        if (in.size() > kMaxHeaderBytes) in.erase(0, in.size() - 3);
        return;
      }
      // The last Content-Length in the block: text left over from a message whose length was
      // wrong comes before the next real header, on its first line.
      std::string header = in.substr(0, header_end);
      std::string folded = header;
      for (char& c : folded) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      size_t at = folded.rfind("content-length:");
      size_t body_start = header_end + 4;
      if (at == std::string::npos) {
        in.erase(0, body_start);
        queue.push_back({nullptr, kParseError, "a message header without Content-Length"});
        continue;
      }
      size_t p = at + 15;
      while (p < header.size() && (header[p] == ' ' || header[p] == '\t')) ++p;
      size_t length = 0, digits = 0;
      bool overflow = false;
      while (p < header.size() && std::isdigit(static_cast<unsigned char>(header[p]))) {
        if (length > (size_t{1} << 40)) overflow = true;
        else length = length * 10 + static_cast<size_t>(header[p] - '0');
        ++p, ++digits;
      }
      if (digits == 0) {
        in.erase(0, body_start);
        queue.push_back({nullptr, kParseError, "Content-Length is not a number"});
        continue;
      }
      if (overflow || length > kMaxMessageBytes) {
        in.erase(0, body_start);
        skip = overflow ? std::string::npos : length;
        queue.push_back({nullptr, kInvalidRequest,
                         fmt::format("a message of {} bytes is refused; the limit is {} bytes (docs/lsp.md)",
                                     overflow ? std::string("too many") : std::to_string(length), kMaxMessageBytes)});
        continue;
      }
      if (in.size() - body_start < length) return;  // The body is still coming.
      Incoming message;
      JsonDomOptions options;
      options.max_depth = 64;
      JsonDomError error;
      if (!ParseJsonDom(std::string_view(in).substr(body_start, length), options, message.body, error)) {
        message.body = nullptr;
        message.error = kParseError;
        message.error_message = "malformed JSON: " + error.message;
      }
      in.erase(0, body_start + length);
      queue.push_back(std::move(message));
    }
  }

  void Send(const json& message) {
    std::string body = message.dump(-1, ' ', false, json::error_handler_t::replace);
    out += "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  }
  void Reply(const json& id, json result) { Send({{"jsonrpc", "2.0"}, {"id", id}, {"result", std::move(result)}}); }
  void Error(const json& id, int code, const std::string& message) {
    Send({{"jsonrpc", "2.0"}, {"id", id}, {"error", {{"code", code}, {"message", message}}}});
  }
  void Notify(const std::string& method, json params) {
    Send({{"jsonrpc", "2.0"}, {"method", method}, {"params", std::move(params)}});
  }

  Document& Doc(const json& params) {
    const json& uri = Need(Need(params, "textDocument"), "uri");
    if (!uri.is_string()) throw BadParams{"the document's uri is not a string"};
    auto it = documents.find(uri.get<std::string>());
    if (it == documents.end()) throw BadParams{"the document is not open: " + uri.get<std::string>()};
    return it->second;
  }

  json Capabilities() const {
    return {{"positionEncoding", "utf-16"},
            {"textDocumentSync", {{"openClose", true}, {"change", 2}, {"save", {{"includeText", false}}}}},
            {"completionProvider", {{"triggerCharacters", {"[", "{", "@", "+", " "}}, {"resolveProvider", false}}},
            {"hoverProvider", true},
            {"definitionProvider", true},
            {"referencesProvider", true},
            {"documentSymbolProvider", true},
            {"codeActionProvider", {{"codeActionKinds", {"quickfix"}}}},
            {"documentFormattingProvider", true},
            {"documentRangeFormattingProvider", true},
            {"semanticTokensProvider", {{"legend", SemanticTokenLegend()}, {"full", true}}}};
  }

  void Open(const json& params) {
    const json& item = Need(params, "textDocument");
    const json& uri = Need(item, "uri");
    const json& text = Need(item, "text");
    if (!uri.is_string() || !text.is_string()) throw BadParams{"textDocument needs a uri and a text"};
    Document doc;
    doc.uri = uri.get<std::string>();
    doc.path = PathFromUri(doc.uri);
    if (doc.path.empty()) doc.path = doc.uri;  // An unsaved buffer ("untitled:1"): names it in messages.
    doc.text = text.get<std::string>();
    if (item.contains("version") && item["version"].is_number_integer()) doc.version = item["version"].get<int>();
    documents[doc.uri] = std::move(doc);
  }

  void Change(const json& params) {
    Document& doc = Doc(params);
    const json& changes = Need(params, "contentChanges");
    if (!changes.is_array()) throw BadParams{"contentChanges is not an array"};
    for (const json& change : changes) {
      const json& text = Need(change, "text");
      if (!text.is_string()) throw BadParams{"a change's text is not a string"};
      if (change.contains("range")) {
        const json& range = change["range"];
        LineIndex index(doc.text);
        size_t a = index.ToOffset(ToPosition(Need(range, "start")));
        size_t b = index.ToOffset(ToPosition(Need(range, "end")));
        if (b < a) std::swap(a, b);
        doc.text.replace(a, b - a, text.get<std::string>());
      } else {
        doc.text = text.get<std::string>();
      }
      doc.Changed();
    }
    const json& id = Need(params, "textDocument");
    if (id.contains("version") && id["version"].is_number_integer()) doc.version = id["version"].get<int>();
    doc.Changed();
  }

  json Request(const std::string& method, const json& params) {
    if (method == "textDocument/completion") return Completion(Doc(params), ctx, ToPosition(Need(params, "position")));
    if (method == "textDocument/hover") return Hover(Doc(params), ctx, ToPosition(Need(params, "position")));
    if (method == "textDocument/definition") return Definition(Doc(params), ctx, ToPosition(Need(params, "position")));
    if (method == "textDocument/references") {
      std::vector<Document*> open;
      for (auto& [uri, d] : documents) open.push_back(&d);
      const json* context = params.is_object() && params.contains("context") ? &params["context"] : nullptr;
      const bool declaration = context && context->is_object() && context->contains("includeDeclaration") &&
                               (*context)["includeDeclaration"].is_boolean() &&
                               (*context)["includeDeclaration"].get<bool>();
      return References(Doc(params), open, ctx, ToPosition(Need(params, "position")), declaration);
    }
    if (method == "textDocument/documentSymbol") return DocumentSymbols(Doc(params), ctx);
    if (method == "textDocument/semanticTokens/full") return SemanticTokens(Doc(params), ctx);
    if (method == "textDocument/codeAction") {
      const json& range = Need(params, "range");
      return CodeActions(Doc(params), ctx, ToPosition(Need(range, "start")), ToPosition(Need(range, "end")));
    }
    if (method == "textDocument/formatting") return Formatting(Doc(params), false, {}, {});
    if (method == "textDocument/rangeFormatting") {
      const json& range = Need(params, "range");
      return Formatting(Doc(params), true, ToPosition(Need(range, "start")), ToPosition(Need(range, "end")));
    }
    throw UnknownMethod{};
  }

  void Handle(Incoming& message, const std::set<std::string>& cancelled) {
    if (message.error) return Error(nullptr, message.error, message.error_message);
    const json& body = message.body;
    if (!body.is_object()) return Error(nullptr, kInvalidRequest, "a message must be a JSON object");
    json id = body.contains("id") ? body["id"] : json(nullptr);
    bool is_request = body.contains("id");
    if (is_request && !id.is_string() && !id.is_number_integer())
      return Error(nullptr, kInvalidRequest, "a request id must be a string or an integer");
    if (!body.contains("method")) return;  // A response to a request we never send: ignore.
    if (!body["method"].is_string()) {
      if (is_request) Error(id, kInvalidRequest, "the method is not a string");
      return;
    }
    const std::string method = body["method"].get<std::string>();
    const json params = body.contains("params") ? body["params"] : json::object();
    if (method == "exit") {
      exited = true;
      return;
    }
    if (is_request && cancelled.count(id.dump())) return Error(id, kRequestCancelled, "cancelled");
    if (!initialized && method != "initialize") {
      if (is_request) Error(id, kServerNotInitialized, "the server is not initialized yet");
      return;
    }
    if (shut_down) {
      if (is_request) Error(id, kInvalidRequest, "the server is shut down");
      return;
    }
    try {
      if (method == "initialize") {
        if (!is_request) return;
        if (initialized) return Error(id, kInvalidRequest, "initialize was already sent");
        initialized = true;
        Reply(id, {{"capabilities", Capabilities()}, {"serverInfo", {{"name", "mien"}}}});
      } else if (method == "initialized" || method == "$/cancelRequest" || method == "$/setTrace") {
      } else if (method == "shutdown") {
        shut_down = true;
        if (is_request) Reply(id, nullptr);
      } else if (method == "textDocument/didOpen") {
        Open(params);
      } else if (method == "textDocument/didChange") {
        Change(params);
      } else if (method == "textDocument/didSave") {
        Doc(params).Changed();  // The modules or timing files it reads may have changed too.
      } else if (method == "textDocument/didClose") {
        Document& doc = Doc(params);
        Notify("textDocument/publishDiagnostics", {{"uri", doc.uri}, {"diagnostics", json::array()}});
        documents.erase(doc.uri);
      } else if (is_request) {
        Reply(id, Request(method, params));
      }
    } catch (const BadParams& e) {
      if (is_request) Error(id, kInvalidParams, method + ": " + e.message);
    } catch (const UnknownMethod&) {
      if (is_request) Error(id, kMethodNotFound, "unknown method " + method);
    } catch (const json::exception& e) {
      if (is_request) Error(id, kInvalidParams, method + ": " + e.what());
    } catch (const std::exception& e) {
      if (is_request) Error(id, kInternalError, method + ": internal error: " + e.what());
    }
  }
};

Server::Server(ServerOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->ctx.search = options.search;
  if (impl_->ctx.search.stdlib_dir.empty()) impl_->ctx.search.stdlib_dir = DefaultStdlibDir();
  if (options.explain_links)
    impl_->ctx.explain_dir = options.explain_dir.empty() ? DefaultExplainDir() : options.explain_dir;
}

Server::~Server() = default;

void Server::Feed(std::string_view bytes) {
  if (impl_->exited) return;
  impl_->in.append(bytes.data(), bytes.size());
  impl_->Frame();
}

bool Server::HasQueued() const { return !impl_->queue.empty(); }

std::string Server::Process(bool publish) {
  Impl& s = *impl_;
  // Requests cancelled before we got to them are answered as cancelled, not computed.
  std::set<std::string> cancelled;
  for (const Incoming& m : s.queue) {
    const json& b = m.body;
    if (b.is_object() && b.contains("method") && b["method"] == "$/cancelRequest" && b.contains("params") &&
        b["params"].is_object() && b["params"].contains("id"))
      cancelled.insert(b["params"]["id"].dump());
  }
  while (!s.queue.empty() && !s.exited) {
    Incoming m = std::move(s.queue.front());
    s.queue.pop_front();
    s.Handle(m, cancelled);
  }
  if (publish && !s.exited) {
    for (auto& [uri, doc] : s.documents) {
      if (!doc.dirty) continue;
      try {
        s.Notify("textDocument/publishDiagnostics", PublishDiagnostics(doc, s.ctx));
      } catch (const std::exception&) {
        doc.dirty = false;  // Out of memory or a bug: never retry forever.
      }
    }
  }
  return std::move(s.out);
}

bool Server::HasPendingDiagnostics() const {
  for (const auto& [uri, doc] : impl_->documents)
    if (doc.dirty) return true;
  return false;
}

bool Server::exited() const { return impl_->exited; }
int Server::exit_code() const { return impl_->shut_down ? 0 : 1; }

namespace {

bool WriteAll(int fd, const std::string& bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

// Reads what is there within `timeout_ms` (-1: wait); false at the end of the input.
bool ReadSome(int fd, Server& server, int timeout_ms, bool& got) {
  got = false;
  pollfd p{fd, POLLIN, 0};
  int r = ::poll(&p, 1, timeout_ms);
  if (r < 0) return errno == EINTR;
  if (r == 0) return true;
  static char buffer[1 << 16];
  ssize_t n = ::read(fd, buffer, sizeof buffer);
  if (n < 0) return errno == EINTR || errno == EAGAIN;
  if (n == 0) return false;
  server.Feed(std::string_view(buffer, static_cast<size_t>(n)));
  got = true;
  return true;
}

}  // namespace

int RunServer(int in_fd, int out_fd, const ServerOptions& options) {
  Server server(options);
  bool open = true;
  while (open && !server.exited()) {
    bool got = false;
    open = ReadSome(in_fd, server, -1, got);
    // Take everything already written before working: a burst of edits is then one analysis.
    while (open && got) open = ReadSome(in_fd, server, 0, got);
    while (true) {
      if (!WriteAll(out_fd, server.Process(/*publish=*/false))) return 1;
      if (server.exited() || !server.HasPendingDiagnostics()) break;
      // Diagnostics wait until the input has been quiet for 5 ms: edits typed in a burst are
      // superseded before they are analysed.
      open = ReadSome(in_fd, server, 5, got);
      if (got) {
        while (open && got) open = ReadSome(in_fd, server, 0, got);
        continue;
      }
      if (!WriteAll(out_fd, server.Process(/*publish=*/true))) return 1;
      break;
    }
  }
  return server.exited() ? server.exit_code() : 1;
}

}  // namespace mien::lsp
