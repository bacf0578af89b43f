// A test client that runs `mien lsp` as a child process over pipes and drives whole sessions:
// diagnostics with UTF-16 ranges, code actions, completion, hover, definition, formatting, a
// burst of edits, and every kind of bad message the server must survive.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

extern char** environ;

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The scene of the four classic problems, with non-ASCII text and an emoji before them on their
// lines, so that UTF-16 columns differ from byte and code-point columns.
const char* kScene =
    "ANNA: Café 😀 I was [listening] all ears, [boredom] then bored.\n"
    "Is [question_brows] this the way to the station?\n"
    "Héllo 😀 [smlie] there.\n"
    "Open [AU26+AU27] wide.\n";

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class Client {
 public:
  explicit Client(const std::vector<std::string>& extra_args = {}) {
    int to_child[2], from_child[2];
    EXPECT_EQ(pipe(to_child), 0);
    EXPECT_EQ(pipe(from_child), 0);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, to_child[0], 0);
    posix_spawn_file_actions_adddup2(&actions, from_child[1], 1);
    posix_spawn_file_actions_addclose(&actions, to_child[1]);
    posix_spawn_file_actions_addclose(&actions, from_child[0]);
    std::vector<std::string> args{MIEN_BINARY, "lsp", "--stdlib", MIEN_STDLIB_DIR};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    EXPECT_EQ(posix_spawn(&pid_, MIEN_BINARY, &actions, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
    close(to_child[0]);
    close(from_child[1]);
    in_ = to_child[1];
    out_ = from_child[0];
    signal(SIGPIPE, SIG_IGN);
  }
  ~Client() {
    if (in_ >= 0) close(in_);
    if (pid_ > 0 && !waited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    close(out_);
  }

  static std::string Frame(const json& j) {
    std::string body = j.dump();
    return "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  }
  void Raw(const std::string& bytes) {
    size_t done = 0;
    while (done < bytes.size()) {
      ssize_t n = write(in_, bytes.data() + done, bytes.size() - done);
      ASSERT_GT(n, 0) << "the server closed its input";
      done += static_cast<size_t>(n);
    }
  }
  void Send(const json& j) { Raw(Frame(j)); }
  int Request(const std::string& method, json params) {
    int id = next_id_++;
    Send({{"jsonrpc", "2.0"}, {"id", id}, {"method", method}, {"params", std::move(params)}});
    return id;
  }
  void Notify(const std::string& method, json params) {
    Send({{"jsonrpc", "2.0"}, {"method", method}, {"params", std::move(params)}});
  }

  // The next message, or null after `timeout_ms` without one.
  json Next(int timeout_ms = 10000) {
    auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (true) {
      size_t header_end = buffer_.find("\r\n\r\n");
      if (header_end != std::string::npos) {
        size_t at = buffer_.find("Content-Length: ");
        EXPECT_EQ(at, 0u) << buffer_.substr(0, 200);
        size_t length = std::stoul(buffer_.substr(at + 16, header_end - at - 16));
        if (buffer_.size() >= header_end + 4 + length) {
          json j = json::parse(buffer_.substr(header_end + 4, length));
          buffer_.erase(0, header_end + 4 + length);
          messages_.push_back(j);
          return j;
        }
      }
      int left = static_cast<int>(
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count());
      if (left <= 0) return nullptr;
      pollfd p{out_, POLLIN, 0};
      if (poll(&p, 1, left) <= 0) return nullptr;
      char chunk[65536];
      ssize_t n = read(out_, chunk, sizeof chunk);
      if (n <= 0) return nullptr;
      buffer_.append(chunk, static_cast<size_t>(n));
    }
  }
  // Messages until one matches; null if none comes in time.
  json WaitFor(const std::function<bool(const json&)>& match, int timeout_ms = 10000) {
    auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (true) {
      int left = static_cast<int>(
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count());
      if (left <= 0) return nullptr;
      json j = Next(left);
      if (j.is_null()) return nullptr;
      if (match(j)) return j;
    }
  }
  json Response(int id, int timeout_ms = 10000) {
    return WaitFor([id](const json& j) { return j.contains("id") && j["id"] == id && !j.contains("method"); },
                   timeout_ms);
  }
  json Diagnostics(const std::string& uri, int version = -1) {
    return WaitFor([&](const json& j) {
      return j.value("method", "") == "textDocument/publishDiagnostics" && j["params"]["uri"] == uri &&
             (version < 0 || j["params"].value("version", -1) == version);
    });
  }
  void Initialize() {
    json r = Response(
        Request("initialize", {{"processId", nullptr}, {"rootUri", nullptr}, {"capabilities", json::object()}}));
    ASSERT_TRUE(r.contains("result")) << r;
    Notify("initialized", json::object());
  }
  // Closes the server's input and returns its exit status.
  int Finish(int timeout_ms = 10000) {
    close(in_);
    in_ = -1;
    auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    int status = 0;
    while (std::chrono::steady_clock::now() < deadline) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        waited_ = true;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      Next(20);
    }
    return -1;
  }
  bool Alive() { return waitpid(pid_, nullptr, WNOHANG) == 0; }
  const std::vector<json>& messages() const { return messages_; }

 private:
  pid_t pid_ = -1;
  int in_ = -1, out_ = -1;
  bool waited_ = false;
  int next_id_ = 1;
  std::string buffer_;
  std::vector<json> messages_;
};

json Pos(int line, int character) { return {{"line", line}, {"character", character}}; }
json Rng(int l0, int c0, int l1, int c1) { return {{"start", Pos(l0, c0)}, {"end", Pos(l1, c1)}}; }

struct Scene {
  fs::path dir = fs::temp_directory_path() / ("mien_lsp_test_" + std::to_string(getpid()));
  fs::path file = dir / "scene.mien";
  std::string uri;
  Scene() {
    fs::create_directories(dir);
    std::ofstream(file) << kScene;
    uri = "file://" + fs::absolute(file).string();
  }
  ~Scene() { fs::remove_all(dir); }
};

json FindCode(const json& diagnostics, const std::string& code) {
  for (const json& d : diagnostics)
    if (d["code"] == code) return d;
  return nullptr;
}

void Open(Client& c, const std::string& uri, const std::string& text, int version = 1) {
  c.Notify("textDocument/didOpen",
           {{"textDocument", {{"uri", uri}, {"languageId", "mien"}, {"version", version}, {"text", text}}}});
}

TEST(LspSession, TheFourClassicProblemsWithUtf16Ranges) {
  Scene s;
  Client c;
  c.Initialize();
  Open(c, s.uri, kScene);
  json pub = c.Diagnostics(s.uri);
  ASSERT_FALSE(pub.is_null());
  const json& d = pub["params"]["diagnostics"];
  ASSERT_EQ(d.size(), 4u) << d.dump(1);
  // "ANNA: Café 😀 I was [": 'é' is one UTF-16 unit (two bytes), the emoji two units (four bytes).
  json opposing = FindCode(d, "W0502"), misplaced = FindCode(d, "W0503"), unknown = FindCode(d, "E0201"),
       exclusive = FindCode(d, "E0501");
  ASSERT_FALSE(opposing.is_null() || misplaced.is_null() || unknown.is_null() || exclusive.is_null()) << d.dump(1);
  EXPECT_EQ(opposing["range"], Rng(0, 42, 0, 51));  // [boredom]
  EXPECT_EQ(misplaced["range"], Rng(1, 3, 1, 19));  // [question_brows]
  EXPECT_EQ(unknown["range"], Rng(2, 10, 2, 15));   // smlie, after "Héllo 😀 ["
  EXPECT_EQ(exclusive["range"], Rng(3, 5, 3, 16));  // [AU26+AU27]
  EXPECT_EQ(opposing["severity"], 2);
  EXPECT_EQ(unknown["severity"], 1);
  EXPECT_EQ(unknown["message"], "unknown emblem 'smlie'; did you mean 'smile'?");
  // The opposite it refers to, as related information; the code's explanation, as a link.
  ASSERT_TRUE(opposing.contains("relatedInformation")) << opposing;
  EXPECT_EQ(opposing["relatedInformation"][0]["location"]["range"], Rng(0, 20, 0, 31));  // [listening]
  EXPECT_EQ(opposing["relatedInformation"][0]["location"]["uri"], s.uri);
  std::string href = unknown["codeDescription"]["href"];
  ASSERT_EQ(href.rfind("file://", 0), 0u) << href;
  std::string explain = Read(href.substr(7));
  EXPECT_NE(explain.find("E0201"), std::string::npos) << explain;

  // The unknown emblem's code action, applied as the editor would, clears it.
  json r = c.Response(c.Request("textDocument/codeAction", {{"textDocument", {{"uri", s.uri}}},
                                                            {"range", unknown["range"]},
                                                            {"context", {{"diagnostics", json::array({unknown})}}}}));
  ASSERT_EQ(r["result"].size(), 1u) << r;
  const json& action = r["result"][0];
  EXPECT_EQ(action["kind"], "quickfix");
  const json& edit = action["edit"]["changes"][s.uri][0];
  EXPECT_EQ(edit["newText"], "smile");
  EXPECT_EQ(edit["range"], Rng(2, 10, 2, 15));
  c.Notify("textDocument/didChange",
           {{"textDocument", {{"uri", s.uri}, {"version", 2}}},
            {"contentChanges", json::array({{{"range", edit["range"]}, {"text", "smile"}}})}});
  pub = c.Diagnostics(s.uri, 2);
  ASSERT_FALSE(pub.is_null());
  EXPECT_EQ(pub["params"]["diagnostics"].size(), 3u) << pub.dump(1);
  EXPECT_TRUE(FindCode(pub["params"]["diagnostics"], "E0201").is_null());

  // Hover on the fixed [smile]: the entry's AUs with their FACS names, and the instance's times.
  r = c.Response(c.Request("textDocument/hover", {{"textDocument", {{"uri", s.uri}}}, {"position", Pos(2, 12)}}));
  std::string hover = r["result"]["contents"]["value"];
  EXPECT_NE(hover.find("**happiness**"), std::string::npos) << hover;
  EXPECT_NE(hover.find("| AU6 | Cheek Raiser | C (0.6) |"), std::string::npos) << hover;
  EXPECT_NE(hover.find("| AU12 | Lip Corner Puller | D (0.8) |"), std::string::npos) << hover;
  EXPECT_NE(hover.find("This instance"), std::string::npos) << hover;
  EXPECT_EQ(r["result"]["range"], Rng(2, 10, 2, 15));

  // Definition of smile: its entry in the stdlib.
  r = c.Response(c.Request("textDocument/definition", {{"textDocument", {{"uri", s.uri}}}, {"position", Pos(2, 11)}}));
  std::string target = r["result"]["uri"];
  EXPECT_EQ(target, "file://" + fs::canonical(fs::path(MIEN_STDLIB_DIR) / "emotions.mien").string());
  std::string emotions = Read(fs::path(MIEN_STDLIB_DIR) / "emotions.mien");
  size_t at = emotions.find("@expression happiness {");
  int line = static_cast<int>(std::count(emotions.begin(), emotions.begin() + static_cast<long>(at), '\n'));
  EXPECT_EQ(r["result"]["range"], Rng(line, 12, line, 21));

  // Completion after "[sm" on a new line: smile, with the meaning of its entry.
  c.Notify("textDocument/didChange",
           {{"textDocument", {{"uri", s.uri}, {"version", 3}}},
            {"contentChanges", json::array({{{"range", Rng(4, 0, 4, 0)}, {"text", "Hi [sm"}}})}});
  r = c.Response(c.Request("textDocument/completion", {{"textDocument", {{"uri", s.uri}}}, {"position", Pos(4, 6)}}));
  json smile;
  for (const json& item : r["result"]["items"])
    if (item["label"] == "smile") smile = item;
  ASSERT_FALSE(smile.is_null()) << r.dump().substr(0, 2000);
  std::string doc = smile["documentation"]["value"];
  EXPECT_NE(doc.find("Felt enjoyment, the Duchenne smile"), std::string::npos) << doc;
  EXPECT_EQ(smile["textEdit"]["range"], Rng(4, 4, 4, 6));
  for (const json& item : r["result"]["items"]) {
    std::string label = item["label"];
    EXPECT_TRUE(label.size() >= 2 && (label[0] == 's' || label[0] == 'S') && (label[1] == 'm' || label[1] == 'M'))
        << label;
  }

  c.Response(c.Request("shutdown", nullptr));
  c.Notify("exit", nullptr);
  EXPECT_EQ(c.Finish(), 0);
}

TEST(LspSession, CompletionContexts) {
  Scene s;
  Client c;
  c.Initialize();
  // (An "@import" line would limit the dictionary to what it imports: it has its own document.)
  std::string text = "@set \n@rule \n@rate 4\n@f\nHi [smile l\n[smile + nod] [AU1\n";
  Open(c, s.uri, text);
  const std::string imports = s.uri + ".imports.mien";
  Open(c, imports, "@import \n");
  auto labels = [&](int line, int character, const std::string& uri = "") {
    json r = c.Response(c.Request("textDocument/completion", {{"textDocument", {{"uri", uri.empty() ? s.uri : uri}}},
                                                              {"position", Pos(line, character)}}));
    std::vector<std::string> out;
    for (const json& item : r["result"]["items"]) out.push_back(item["label"]);
    return out;
  };
  auto has = [](const std::vector<std::string>& v, const std::string& x) {
    return std::find(v.begin(), v.end(), x) != v.end();
  };
  std::vector<std::string> l = labels(0, 5);
  EXPECT_TRUE(has(l, "blend") && has(l, "timing.turn-pause")) << l.size();
  l = labels(1, 6);
  EXPECT_TRUE(has(l, "opposing-nearby") && has(l, "W0502"));
  l = labels(0, 8, imports);
  EXPECT_TRUE(has(l, "stdlib") && has(l, "stdlib.emotions"));
  l = labels(3, 2);
  EXPECT_EQ(l, (std::vector<std::string>{"fps"}));
  l = labels(4, 11);
  EXPECT_TRUE(has(l, "left")) << l.size();
  EXPECT_FALSE(has(l, "smile"));
  l = labels(5, 9);  // After "smile + n": names again.
  EXPECT_TRUE(has(l, "nod"));
  l = labels(5, 18);  // "[AU1": raw AUs with their FACS names.
  EXPECT_TRUE(has(l, "AU1") && has(l, "AU12"));
}

TEST(LspSession, FormattingReturnsTheEditsOfMienFmt) {
  Scene s;
  std::string messy = "@fps   25 # rate\n\n\n\nANNA: [ smile   60% ] Hi.   \n{ nod : yes}\n";
  std::ofstream(s.dir / "messy.mien") << messy;
  // What `mien fmt -` writes for the same text.
  std::string cmd = std::string(MIEN_BINARY) + " fmt - < " + (s.dir / "messy.mien").string() + " > " +
                    (s.dir / "formatted.mien").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::string expected = Read(s.dir / "formatted.mien");
  ASSERT_NE(expected, messy);
  Client c;
  c.Initialize();
  Open(c, s.uri, messy);
  json r = c.Response(c.Request("textDocument/formatting", {{"textDocument", {{"uri", s.uri}}},
                                                            {"options", {{"tabSize", 2}, {"insertSpaces", true}}}}));
  ASSERT_TRUE(r["result"].is_array()) << r;
  // Apply the edits from the last to the first, as LSP edits refer to the original text.
  std::vector<std::string> lines;
  {
    std::string cur;
    for (char ch : messy) {
      cur += ch;
      if (ch == '\n') lines.push_back(cur), cur.clear();
    }
    lines.push_back(cur);
  }
  auto offset = [&](const json& p) {
    size_t o = 0;
    for (int i = 0; i < p["line"].get<int>(); ++i) o += lines[static_cast<size_t>(i)].size();
    return o + p["character"].get<size_t>();  // ASCII text: UTF-16 units are bytes.
  };
  std::string text = messy;
  json edits = r["result"];
  for (size_t i = edits.size(); i-- > 0;) {
    size_t a = offset(edits[i]["range"]["start"]), b = offset(edits[i]["range"]["end"]);
    text.replace(a, b - a, edits[i]["newText"].get<std::string>());
  }
  EXPECT_EQ(text, expected);
  // Range formatting of the first line only changes that line.
  r = c.Response(
      c.Request("textDocument/rangeFormatting",
                {{"textDocument", {{"uri", s.uri}}}, {"range", Rng(0, 0, 0, 3)}, {"options", json::object()}}));
  ASSERT_EQ(r["result"].size(), 1u) << r;
  EXPECT_EQ(r["result"][0]["range"]["start"], Pos(0, 0));
  // The comment keeps its column (10): formatting moves only what it must.
  EXPECT_EQ(r["result"][0]["newText"].get<std::string>().rfind("@fps 25   # rate\n", 0), 0u) << r;
}

TEST(LspSession, ABurstOfEditsEndsWithDiagnosticsForTheLastVersionOnly) {
  Scene s;
  Client c;
  c.Initialize();
  Open(c, s.uri, "Hello.\n", 1);
  ASSERT_FALSE(c.Diagnostics(s.uri, 1).is_null());
  std::string burst;
  for (int v = 2; v <= 101; ++v) {
    burst += Client::Frame(
        {{"jsonrpc", "2.0"},
         {"method", "textDocument/didChange"},
         {"params",
          {{"textDocument", {{"uri", s.uri}, {"version", v}}},
           {"contentChanges", json::array({{{"range", Rng(0, 0, 0, 0)}, {"text", v == 101 ? "[smlie] " : "x"}}})}}}});
  }
  c.Raw(burst);
  json last = c.Diagnostics(s.uri, 101);
  ASSERT_FALSE(last.is_null());
  ASSERT_EQ(last["params"]["diagnostics"].size(), 1u) << last;
  EXPECT_EQ(last["params"]["diagnostics"][0]["code"], "E0201");
  // Nothing for the versions in between.
  int published = 0;
  for (const json& m : c.messages()) {
    if (m.value("method", "") != "textDocument/publishDiagnostics") continue;
    int v = m["params"]["version"];
    EXPECT_TRUE(v == 1 || v == 101) << v;
    ++published;
  }
  EXPECT_EQ(published, 2);
  // And a hover right after sees the last text.
  json r = c.Response(c.Request("textDocument/hover", {{"textDocument", {{"uri", s.uri}}}, {"position", Pos(0, 2)}}));
  EXPECT_NE(r["result"]["contents"]["value"].get<std::string>().find("E0201"), std::string::npos) << r;
}

TEST(LspRobustness, BadMessagesGetErrorsAndTheServerStays) {
  Client c;
  // A request before initialize.
  json r = c.Response(
      c.Request("textDocument/hover", {{"textDocument", {{"uri", "file:///x.mien"}}}, {"position", Pos(0, 0)}}));
  EXPECT_EQ(r["error"]["code"], -32002);
  c.Initialize();
  // Malformed JSON.
  c.Raw("Content-Length: 9\r\n\r\n{\"id\": 1,");
  r = c.WaitFor([](const json& j) { return j.contains("error") && j["id"].is_null(); });
  EXPECT_EQ(r["error"]["code"], -32700) << r;
  // A Content-Length shorter than the body: the rest is noise until the next header.
  std::string body = json({{"jsonrpc", "2.0"}, {"id", 77}, {"method", "shutdownx"}}).dump();
  c.Raw("Content-Length: 5\r\n\r\n" + body);
  r = c.WaitFor([](const json& j) { return j.contains("error") && j["id"].is_null(); });
  EXPECT_EQ(r["error"]["code"], -32700) << r;
  // An unknown method.
  r = c.Response(c.Request("mien/nothing", json::object()));
  EXPECT_EQ(r["error"]["code"], -32601);
  // Wrong params.
  r = c.Response(c.Request("textDocument/hover", {{"textDocument", 5}}));
  EXPECT_EQ(r["error"]["code"], -32602);
  r = c.Response(
      c.Request("textDocument/hover", {{"textDocument", {{"uri", "file:///not/open.mien"}}}, {"position", Pos(0, 0)}}));
  EXPECT_EQ(r["error"]["code"], -32602);
  // Not an object, a bad id, nesting deeper than the limit.
  c.Raw(Client::Frame(json::array({1, 2})));
  r = c.WaitFor([](const json& j) { return j.contains("error"); });
  EXPECT_EQ(r["error"]["code"], -32600);
  c.Raw(Client::Frame(json{{"jsonrpc", "2.0"}, {"id", json::array()}, {"method", "x"}}));
  r = c.WaitFor([](const json& j) { return j.contains("error"); });
  EXPECT_EQ(r["error"]["code"], -32600);
  c.Raw("Content-Length: 2000\r\n\r\n" + std::string(1000, '[') + std::string(1000, ']'));
  r = c.WaitFor([](const json& j) { return j.contains("error"); });
  EXPECT_EQ(r["error"]["code"], -32700);
  // A 50 MB message is refused past the 32 MiB limit, without being read into memory.
  std::string big = "Content-Length: 52428800\r\n\r\n";
  c.Raw(big);
  std::string chunk(1 << 20, ' ');
  for (int i = 0; i < 50; ++i) c.Raw(chunk);
  r = c.WaitFor([](const json& j) { return j.contains("error") && j["id"].is_null(); }, 30000);
  EXPECT_EQ(r["error"]["code"], -32600) << r;
  EXPECT_NE(r["error"]["message"].get<std::string>().find("52428800"), std::string::npos);
  // A request cancelled in the same write as itself.
  std::string pair = Client::Frame({{"jsonrpc", "2.0"},
                                    {"id", 500},
                                    {"method", "textDocument/documentSymbol"},
                                    {"params", {{"textDocument", {{"uri", "file:///x.mien"}}}}}}) +
                     Client::Frame({{"jsonrpc", "2.0"}, {"method", "$/cancelRequest"}, {"params", {{"id", 500}}}});
  c.Raw(pair);
  r = c.Response(500);
  EXPECT_EQ(r["error"]["code"], -32800);
  // Still answering.
  r = c.Response(c.Request("shutdown", nullptr));
  EXPECT_TRUE(r.contains("result"));
  r = c.Response(c.Request("textDocument/hover", json::object()));
  EXPECT_EQ(r["error"]["code"], -32600);  // After shutdown.
  c.Notify("exit", nullptr);
  EXPECT_EQ(c.Finish(), 0);
}

TEST(LspRobustness, ExitWithoutShutdownIsAnErrorAndEndOfInputEndsTheServer) {
  {
    Client c;
    c.Initialize();
    c.Notify("exit", nullptr);
    EXPECT_EQ(c.Finish(), 1);
  }
  {
    Client c;
    c.Initialize();
    EXPECT_EQ(c.Finish(), 1);
  }
}

// Find references: every use of the entry at the cursor, across the open documents (an emblem
// names its entry by any of the entry's emblems), the @expression itself when asked for.
TEST(LspSession, ReferencesAcrossOpenDocuments) {
  Scene s;
  Client c;
  c.Initialize();
  Open(c, s.uri, "ANNA: Hi [smile] there, [smile] again.\nBEN: [frown] No.\n");
  const std::string other = "file://" + fs::absolute(s.dir / "other.mien").string();
  Open(c, other, "CARL: Well [happiness] then.\n");
  const std::string module = "file://" + fs::absolute(s.dir / "module.mien").string();
  Open(c, module, "@expression wave {\n  au AU1 A\n}\nDANA: [wave] hello.\n");
  auto references = [&](const std::string& uri, json position, bool declaration) {
    json r = c.Response(c.Request("textDocument/references", {{"textDocument", {{"uri", uri}}},
                                                              {"position", position},
                                                              {"context", {{"includeDeclaration", declaration}}}}));
    std::vector<std::string> got;
    for (const json& l : r["result"]) {
      const json& a = l["range"]["start"];
      const json& b = l["range"]["end"];
      got.push_back(l["uri"].get<std::string>() + " " + std::to_string(a["line"].get<int>()) + ":" +
                    std::to_string(a["character"].get<int>()) + "-" + std::to_string(b["line"].get<int>()) + ":" +
                    std::to_string(b["character"].get<int>()));
    }
    return got;
  };
  std::vector<std::string> smile = references(s.uri, Pos(0, 11), false);
  std::sort(smile.begin(), smile.end());
  EXPECT_EQ(smile, (std::vector<std::string>{other + " 0:12-0:21", s.uri + " 0:10-0:15", s.uri + " 0:25-0:30"}));
  // With the declaration: the entry's @expression in the stdlib, first.
  std::vector<std::string> with = references(other, Pos(0, 14), true);
  ASSERT_EQ(with.size(), 4u);
  std::string emotions = Read(fs::path(MIEN_STDLIB_DIR) / "emotions.mien");
  size_t at = emotions.find("@expression happiness {");
  int line = static_cast<int>(std::count(emotions.begin(), emotions.begin() + static_cast<long>(at), '\n'));
  EXPECT_EQ(with[0], "file://" + fs::canonical(fs::path(MIEN_STDLIB_DIR) / "emotions.mien").string() + " " +
                         std::to_string(line) + ":12-" + std::to_string(line) + ":21");
  EXPECT_EQ(references(s.uri, Pos(1, 7), false), (std::vector<std::string>{s.uri + " 1:6-1:11"}));  // frown
  // From the name of an @expression the document defines, to its uses.
  EXPECT_EQ(references(module, Pos(0, 13), false), (std::vector<std::string>{module + " 3:7-3:11"}));
  // Nothing named at the cursor: no references.
  EXPECT_EQ(references(s.uri, Pos(0, 7), true), std::vector<std::string>{});
}

TEST(LspSession, SymbolsAndSemanticTokens) {
  Scene s;
  Client c;
  c.Initialize();
  std::string text = "@fps 25 # header\n@expression wave {\n  au AU1 A\n}\nANNA: Hi [smile 60%] there.\nBEN: Yes.\n";
  Open(c, s.uri, text);
  json r = c.Response(c.Request("textDocument/documentSymbol", {{"textDocument", {{"uri", s.uri}}}}));
  std::vector<std::string> names;
  for (const json& sym : r["result"]) names.push_back(sym["name"]);
  EXPECT_EQ(names, (std::vector<std::string>{"ANNA", "BEN", "@fps 25", "@expression wave"})) << r;
  r = c.Response(c.Request("textDocument/semanticTokens/full", {{"textDocument", {{"uri", s.uri}}}}));
  // (line, start, length, type) decoded: @fps, 25, the comment, @expression, au, ANNA:, smile, 60%, BEN:.
  std::vector<std::array<int, 4>> got;
  int line = 0, start = 0;
  const json& data = r["result"]["data"];
  for (size_t i = 0; i + 4 < data.size() + 1; i += 5) {
    line += data[i].get<int>();
    start = data[i].get<int>() == 0 ? start + data[i + 1].get<int>() : data[i + 1].get<int>();
    got.push_back({line, start, data[i + 2].get<int>(), data[i + 3].get<int>()});
  }
  std::vector<std::array<int, 4>> want = {{0, 0, 4, 0}, {0, 5, 2, 6},  {0, 8, 8, 4},  {1, 0, 11, 0}, {2, 2, 2, 7},
                                          {4, 0, 5, 3}, {4, 10, 5, 1}, {4, 16, 3, 2}, {5, 0, 4, 3}};
  EXPECT_EQ(got, want);
}

}  // namespace
