// The only source file that includes ANTLR-generated headers (see grammar/CMakeLists.txt).
#include "mien/syntax/parse.h"

#include <algorithm>
#include <cstring>
#include <optional>
#include <unordered_map>

#include <fmt/format.h>

#include "MienLexer.h"
#include "MienParser.h"
#include "antlr4-runtime.h"

namespace mien {

using grammar::MienLexer;
using grammar::MienParser;

size_t FindInvalidUtf8(std::string_view text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  size_t n = text.size(), i = 0;
  while (i < n) {
    unsigned char c = s[i];
    size_t len;
    uint32_t cp;
    if (c < 0x80) {
      ++i;
      continue;
    }
    if ((c & 0xE0) == 0xC0) {
      len = 2;
      cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3;
      cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4;
      cp = c & 0x07;
    } else return i;
    if (i + len > n) return i;
    for (size_t k = 1; k < len; ++k) {
      if ((s[i + k] & 0xC0) != 0x80) return i;
      cp = (cp << 6) | (s[i + k] & 0x3F);
    }
    // Overlong forms, surrogates and values past U+10FFFF are invalid UTF-8 too.
    if ((len == 2 && cp < 0x80) || (len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000) || cp > 0x10FFFF ||
        (cp >= 0xD800 && cp <= 0xDFFF))
      return i;
    i += len;
  }
  return std::string_view::npos;
}

namespace {

// ANTLR positions count code points; our ranges count bytes.
class OffsetMap {
 public:
  explicit OffsetMap(std::string_view text) {
    byte_of_.reserve(text.size() + 1);
    for (uint32_t i = 0; i < text.size(); ++i) {
      if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) byte_of_.push_back(i);
    }
    byte_of_.push_back(static_cast<uint32_t>(text.size()));
  }
  uint32_t Byte(size_t code_point) const { return byte_of_[std::min(code_point, byte_of_.size() - 1)]; }

 private:
  std::vector<uint32_t> byte_of_;
};

// Friendly names for tokens in ANTLR's messages ("expecting RBRACK" -> "expecting ']'").
std::string Friendly(std::string msg) {
  static const std::pair<const char*, const char*> kNames[] = {
      {"RBRACK", "']'"},
      {"LBRACK", "'['"},
      {"RBRACE", "'}'"},
      {"LBRACE", "'{'"},
      {"LCURLY", "'{'"},
      {"RCURLY", "'}'"},
      {"COLON", "':'"},
      {"PLUS", "'+'"},
      {"EQ", "'='"},
      {"COMMA", "','"},
      {"IDENT", "a name"},
      {"AU_REF", "an AU"},
      {"STRING", "a string"},
      {"NUMBER", "a number"},
      {"DURATION", "a duration"},
      {"PERCENT", "a percentage"},
      {"NEWLINE", "end of line"},
      {"D_END", "end of line"},
      {"SEP", "end of line"},
      {"BAD_CHAR", "a stray character"},
      {"'<EOF>'", "end of file"},
      {"<EOF>", "end of file"},
      {"STRAY_RBRACK", "']'"},
      {"WORD", "a word"},
      {"PUNCT", "punctuation"},
      {"EMOTICON", "an emoticon"},
      {"SPEAKER", "a speaker tag"},
      {"AT", "'@'"},
      {"ESCAPE", "an escape"},
  };
  // Replace whole identifiers only, longest names first so "RBRACK" is not hit inside "STRAY_RBRACK".
  std::string out;
  size_t i = 0;
  while (i < msg.size()) {
    bool replaced = false;
    if (i == 0 || !(std::isalnum(static_cast<unsigned char>(msg[i - 1])) || msg[i - 1] == '_')) {
      const char* best = nullptr;
      size_t best_len = 0;
      const char* best_repl = nullptr;
      for (const auto& [name, repl] : kNames) {
        size_t len = std::strlen(name);
        if (len > best_len && msg.compare(i, len, name) == 0) {
          size_t after = i + len;
          bool ends =
              after >= msg.size() || !(std::isalnum(static_cast<unsigned char>(msg[after])) || msg[after] == '_');
          if (ends || name[0] == '\'' || name[0] == '<') {
            best = name;
            best_len = len;
            best_repl = repl;
          }
        }
      }
      if (best) {
        out += best_repl;
        i += best_len;
        replaced = true;
      }
    }
    if (!replaced) out += msg[i++];
  }
  return out;
}

// Characters an editor shows as nothing or as a plain space: messages name them by code point,
// since quoting one ("extraneous input ' '") shows the writer nothing.
const char* InvisibleName(uint32_t cp) {
  switch (cp) {
    case 0x00A0: return "no-break space";
    case 0x00AD: return "soft hyphen";
    case 0x2007: return "figure space";
    case 0x2009: return "thin space";
    case 0x200A: return "hair space";
    case 0x200B: return "zero-width space";
    case 0x200C: return "zero-width non-joiner";
    case 0x200D: return "zero-width joiner";
    case 0x200E: return "left-to-right mark";
    case 0x200F: return "right-to-left mark";
    case 0x202F: return "narrow no-break space";
    case 0x2060: return "word joiner";
    case 0x3000: return "ideographic space";
    case 0xFEFF: return "zero-width no-break space";
    default: return nullptr;
  }
}

// The first code point of valid UTF-8 `text` (0 if empty).
uint32_t FirstCodePoint(std::string_view text) {
  if (text.empty()) return 0;
  auto c = static_cast<unsigned char>(text[0]);
  size_t len = c < 0x80 ? 1 : (c & 0xE0) == 0xC0 ? 2 : (c & 0xF0) == 0xE0 ? 3 : 4;
  uint32_t cp = len == 1 ? c : len == 2 ? (c & 0x1F) : len == 3 ? (c & 0x0F) : (c & 0x07);
  for (size_t k = 1; k < len && k < text.size(); ++k) cp = (cp << 6) | (static_cast<unsigned char>(text[k]) & 0x3F);
  return cp;
}

// Turns syntax errors into diagnostics; counts those past the cap.
class ErrorListener : public antlr4::BaseErrorListener {
 public:
  ErrorListener(FileId file, Diagnostics& diagnostics, const OffsetMap& offsets, int cap)
      : file_(file),
        diagnostics_(diagnostics),
        offsets_(offsets),
        cap_(cap),
        text_(diagnostics.sources().file(file).text()) {}

  void syntaxError(antlr4::Recognizer* recognizer, antlr4::Token* offending, size_t, size_t, const std::string& msg,
                   std::exception_ptr) override {
    antlr4::misc::IntervalSet expected;
    if (auto* parser = dynamic_cast<antlr4::Parser*>(recognizer)) expected = parser->getExpectedTokens();
    auto expects = [&](size_t token) { return expected.contains(token); };
    SourceRange range{file_, 0, 0};
    DiagKind kind = DiagKind::SyntaxError;
    std::string message = Friendly(msg);
    if (offending) {
      size_t start = offending->getStartIndex(), stop = offending->getStopIndex();
      if (offending->getType() == antlr4::Token::EOF || stop < start) {
        range.begin = range.end = offsets_.Byte(start);
      } else {
        range.begin = offsets_.Byte(start);
        range.end = offsets_.Byte(stop + 1);
      }
      size_t type = offending->getType();
      bool at_end = type == MienLexer::NEWLINE || type == antlr4::Token::EOF;
      if (type == antlr4::Token::EOF && expects(MienLexer::RBRACE)) {
        kind = DiagKind::UnclosedEmblem;
        message = "the span is not closed: '}' expected before the end of the file";
        // Say where it opened: the error sits at the end of the file, far from the '{'.
        if (auto* parser = dynamic_cast<antlr4::Parser*>(recognizer)) {
          for (antlr4::tree::ParseTree* ctx = parser->getContext(); ctx; ctx = ctx->parent) {
            if (auto* span = dynamic_cast<MienParser::SpanContext*>(ctx)) {
              uint32_t at = offsets_.Byte(span->getStart()->getStartIndex());
              open_note_ = DiagNote{SourceRange{file_, at, at + 1}, "the span opened here"};
              break;
            }
          }
        }
      } else if (type == antlr4::Token::EOF && expects(MienLexer::RCURLY)) {
        kind = DiagKind::UnclosedEmblem;
        message = "the definition block is not closed: '}' expected before the end of the file";
        // The block swallowed every line after it; the '{' is where the writer must look.
        if (auto* parser = dynamic_cast<antlr4::Parser*>(recognizer)) {
          for (antlr4::tree::ParseTree* ctx = parser->getContext(); ctx; ctx = ctx->parent) {
            if (auto* block = dynamic_cast<MienParser::BlockContext*>(ctx)) {
              uint32_t at = offsets_.Byte(block->getStart()->getStartIndex());
              open_note_ = DiagNote{range, "the file ends here, inside the block"};
              // The errors inside it were dialogue read as fields: the '{' is the one problem.
              count_ -= static_cast<int>(deferred_.size());
              deferred_.clear();
              range = SourceRange{file_, at, at + 1};
              message =
                  "this definition block is not closed: '}' expected, and every line after it is read as "
                  "its fields";
              break;
            }
          }
        }
      } else if (at_end && expects(MienLexer::RBRACK)) {
        kind = DiagKind::UnclosedEmblem;
        message = "the emblem is not closed: ']' expected before the end of the line";
      } else if (expects(MienLexer::COLON) && !expects(MienLexer::RBRACK)) {
        kind = DiagKind::UnclosedEmblem;
        message = "the span's head is not closed: ':' expected between the emblem and the words it covers";
      }
    }
    if (offending && offending->getType() == MienLexer::BAD_CHAR && range.end > range.begin) {
      uint32_t cp = FirstCodePoint(std::string_view(text_).substr(range.begin, range.end - range.begin));
      if (const char* name = InvisibleName(cp)) {
        kind = DiagKind::SyntaxError;
        message = fmt::format(
            "the invisible character U+{:04X} ({}) is not allowed here; replace it with a plain "
            "space or delete it",
            cp, name);
      }
    }
    // "@import chars/maya.mien": the AST builder reports the unquoted path once, with the fix.
    if (offending && offending->getType() == MienLexer::BAD_CHAR && InImport(recognizer)) return;
    if (++count_ > cap_) return;
    // Errors inside a definition block wait: if the block turns out to be unclosed, they were
    // the rest of the file read as fields, and only the unclosed '{' is reported.
    if (!open_note_ && InBlock(recognizer)) {
      deferred_.push_back({kind, range, message});
      return;
    }
    Flush();
    Diagnostic& d = diagnostics_.Emit(kind, range, message);
    if (open_note_) d.notes.push_back(*open_note_);
    open_note_.reset();
  }

  // Emits the errors held back inside a block (it closed, or another error came after it).
  void Flush() {
    for (const Deferred& e : deferred_) diagnostics_.Emit(e.kind, e.range, e.message);
    deferred_.clear();
  }

  int count() const { return count_; }

  static bool InBlock(antlr4::Recognizer* recognizer) {
    auto* parser = dynamic_cast<antlr4::Parser*>(recognizer);
    if (!parser) return false;
    for (antlr4::tree::ParseTree* ctx = parser->getContext(); ctx; ctx = ctx->parent) {
      if (dynamic_cast<MienParser::BlockContext*>(ctx)) return true;
    }
    return false;
  }

  static bool InImport(antlr4::Recognizer* recognizer) {
    auto* parser = dynamic_cast<antlr4::Parser*>(recognizer);
    if (!parser) return false;
    for (antlr4::tree::ParseTree* ctx = parser->getContext(); ctx; ctx = ctx->parent) {
      if (auto* d = dynamic_cast<MienParser::DirectiveContext*>(ctx))
        return d->IDENT() && d->IDENT()->getText() == "import";
    }
    return false;
  }

 private:
  FileId file_;
  Diagnostics& diagnostics_;
  const OffsetMap& offsets_;
  int cap_;
  int count_ = 0;
  std::optional<DiagNote> open_note_;
  const std::string& text_;
  struct Deferred {
    DiagKind kind;
    SourceRange range;
    std::string message;
  };
  std::vector<Deferred> deferred_;
};

std::string Unquote(const std::string& text) {
  std::string out;
  for (size_t i = 1; i + 1 < text.size(); ++i) {
    if (text[i] == '\\' && i + 2 < text.size()) {
      char c = text[++i];
      out += c == 'n' ? '\n' : c == 't' ? '\t' : c;
    } else {
      out += text[i];
    }
  }
  return out;
}

bool IsPausePunct(const std::string& p) {
  static const char* kPauses[] = {",", ";", ":", ".", "!", "?", "\u2026", "-", "\u2013", "\u2014"};
  for (const char* k : kPauses) {
    if (p == k) return true;
  }
  return false;
}

// Walks the flat parse tree once, building the Script.
class AstBuilder {
 public:
  AstBuilder(Script& script, Diagnostics& diagnostics, const OffsetMap& offsets, antlr4::CommonTokenStream& tokens,
             int& reported, int cap)
      : script_(script),
        diagnostics_(diagnostics),
        offsets_(offsets),
        tokens_(tokens),
        source_(diagnostics.sources().file(script.file).text()),
        reported_(reported),
        cap_(cap) {
    script_.speakers.push_back("main");
    script_.turn_speaker.push_back(0);
    script_.turn_ranges.push_back(SourceRange{script_.file, 0, 0});
  }

  void Build(MienParser::FileContext* file) {
    for (MienParser::ElementContext* element : file->element()) Element(element);
    EndTurn();
    ReportLookalikes();
  }

 private:
  // An element's alternatives differ in their first token, so that token picks the one getter to
  // ask (each generated getter scans the children with a dynamic_cast). Error recovery can leave
  // an element without the expected child; then every getter is asked, as the grammar lists them.
  void Element(MienParser::ElementContext* element) {
    switch (element->getStart()->getType()) {
      case MienLexer::AT:
        if (auto* d = element->directive()) return Directive(d);
        break;
      case MienLexer::NEWLINE:
        if (auto* n = element->NEWLINE()) return Newline(n->getSymbol());
        break;
      case MienLexer::STRAY_RBRACK:
      case MienLexer::RBRACE:
        if (auto* s = element->stray()) return Stray(s->getStart());
        break;
      default:
        if (auto* t = element->textItem()) return TextItem(t, /*top_level=*/true);
        break;
    }
    if (auto* d = element->directive()) {
      Directive(d);
    } else if (auto* t = element->textItem()) {
      TextItem(t, /*top_level=*/true);
    } else if (element->NEWLINE()) {
      Newline(element->NEWLINE()->getSymbol());
    } else if (auto* s = element->stray()) {
      Stray(s->getStart());
    }
  }

  // The token's text as written: the source bytes it spans (cheaper than ANTLR's getText(), which
  // converts from its UTF-32 buffer).
  std::string TextOf(antlr4::Token* token) const {
    // Tokens conjured by error recovery ("<missing IDENT>") and EOF have no source bytes.
    if (token->getStartIndex() == INVALID_INDEX || token->getType() == antlr4::Token::EOF) return token->getText();
    SourceRange r = RangeOf(token, token);
    return source_.substr(r.begin, r.end - r.begin);
  }

  SourceRange RangeOf(antlr4::Token* start, antlr4::Token* stop) const {
    // Error recovery conjures missing tokens with INVALID_INDEX positions (stop + 1 would wrap to 0).
    if (!start || start->getStartIndex() == INVALID_INDEX) return {script_.file, 0, 0};
    if (!stop || stop->getStopIndex() == INVALID_INDEX || stop->getStopIndex() < start->getStartIndex() ||
        stop->getType() == antlr4::Token::EOF)
      stop = start;
    if (start->getType() == antlr4::Token::EOF) {
      uint32_t at = offsets_.Byte(start->getStartIndex());
      return {script_.file, at, at};
    }
    return {script_.file, offsets_.Byte(start->getStartIndex()), offsets_.Byte(stop->getStopIndex() + 1)};
  }
  SourceRange RangeOf(antlr4::ParserRuleContext* ctx) const { return RangeOf(ctx->getStart(), ctx->getStop()); }
  SourceRange RangeOf(antlr4::tree::TerminalNode* node) const { return RangeOf(node->getSymbol(), node->getSymbol()); }

  ValueToken Value(antlr4::Token* token) const {
    ValueToken v;
    v.range = RangeOf(token, token);
    v.text = TextOf(token);
    switch (token->getType()) {
      case MienLexer::STRING:
        v.kind = ValueToken::Kind::String;
        v.text = Unquote(v.text);
        break;
      case MienLexer::NUMBER: v.kind = ValueToken::Kind::Number; break;
      case MienLexer::DURATION: v.kind = ValueToken::Kind::Duration; break;
      case MienLexer::PERCENT: v.kind = ValueToken::Kind::Percent; break;
      case MienLexer::AU_REF: v.kind = ValueToken::Kind::AuRef; break;
      case MienLexer::COMMA: v.kind = ValueToken::Kind::Comma; break;
      case MienLexer::EQ: v.kind = ValueToken::Kind::Eq; break;
      case MienLexer::PLUS: v.kind = ValueToken::Kind::Plus; break;
      default: v.kind = ValueToken::Kind::Ident; break;
    }
    return v;
  }

  void Directive(MienParser::DirectiveContext* ctx) {
    mien::Directive d;
    d.range = RangeOf(ctx->getStart(), ctx->block() ? ctx->block()->getStop() : ctx->getStop());
    if (auto* name = ctx->IDENT(); name && !Missing(name)) {
      d.name = TextOf(name->getSymbol());
      d.name_range = RangeOf(name);
    } else {
      // "@" alone: the parser already reported it; name the '@' itself so later passes can point at it.
      d.name_range = RangeOf(ctx->AT());
    }
    for (auto* arg : ctx->arg()) d.args.push_back(Value(arg->getStart()));
    if (d.name == "import") UnquotedImportPath(ctx, d);
    if (auto* block = ctx->block()) {
      d.has_block = true;
      d.block_unclosed = Missing(block->RCURLY());
      for (auto* f : block->field()) {
        Field field;
        field.key = TextOf(f->IDENT()->getSymbol());
        field.key_range = RangeOf(f->IDENT());
        field.range = RangeOf(f);
        for (auto* arg : f->arg()) field.values.push_back(Value(arg->getStart()));
        d.fields.push_back(std::move(field));
      }
    }
    d.after_dialogue = script_.has_dialogue;
    script_.directives.push_back(std::move(d));
    line_has_content_ = false;  // The directive consumed its line's end.
  }

  // "@import chars/maya.mien" (a path without quotes): one error with the quoted form as a fix, and
  // the path is imported as if quoted, so nothing else is reported about it.
  void UnquotedImportPath(MienParser::DirectiveContext* ctx, mien::Directive& d) {
    size_t first = ctx->getStart()->getTokenIndex(), last = ctx->getStop()->getTokenIndex();
    bool bad = false;
    size_t from = 0, to = 0;
    for (size_t i = first + 2; i <= last && i < tokens_.size(); ++i) {
      antlr4::Token* t = tokens_.get(i);
      size_t type = t->getType();
      if (type == MienLexer::D_END || type == antlr4::Token::EOF || type == MienLexer::D_COMMENT) break;
      if (type == MienLexer::D_WS) continue;
      if (type == MienLexer::BAD_CHAR) bad = true;
      if (!from) from = i;
      to = i;
    }
    if (!bad || !from) return;
    SourceRange range = RangeOf(tokens_.get(from), tokens_.get(to));
    std::string path = source_.substr(range.begin, range.end - range.begin);
    if (path.find_first_of(" \t\",") != std::string::npos) return;  // Not one path: leave the parser's errors.
    Diagnostic& diag = Report(DiagKind::SyntaxError, range,
                              fmt::format("a path in @import is written in quotes: @import \"{}\"", path));
    diag.fix = FixIt{range, "\"" + path + "\""};
    d.args.clear();
    d.args.push_back(ValueToken{ValueToken::Kind::String, path, range});
  }

  void Newline(antlr4::Token* newline) {
    // A line holding only a comment is not a blank line: it must not end the turn.
    size_t index = newline->getTokenIndex();
    for (size_t i = index; i-- > 0;) {
      size_t type = tokens_.get(i)->getType();
      if (type == MienLexer::COMMENT || type == MienLexer::PRAGMA) line_has_content_ = true;
      if (type != MienLexer::WS) break;
    }
    if (!line_has_content_ && saw_text_in_turn_) blank_pending_ = true;
    line_has_content_ = false;
  }

  void Stray(antlr4::Token* token) {
    bool brace = token->getType() == MienLexer::RBRACE;
    Report(DiagKind::SyntaxError, RangeOf(token, token),
           brace ? "'}' without a matching '{'" : "']' without a matching '['");
  }

  void StartTurnIfBlank() {
    if (blank_pending_) {
      blank_pending_ = false;
      NewTurn(current_speaker_, SourceRange{});
    }
  }

  void NewTurn(int speaker, SourceRange range) {
    EndTurn();
    if (saw_text_in_turn_ || turn_started_) {
      SpeechToken brk;
      brk.kind = SpeechToken::Kind::TurnBreak;
      brk.range = range;
      script_.speech.push_back(brk);
      script_.turn_speaker.push_back(speaker);
      script_.turn_ranges.push_back(range);
      ++turn_;
    } else {
      script_.turn_speaker.back() = speaker;
      script_.turn_ranges.back() = range;
    }
    current_speaker_ = speaker;
    saw_text_in_turn_ = false;
    turn_started_ = true;
  }

  // Points still waiting for a next word find none in this turn.
  void EndTurn() { pending_points_.clear(); }

  // Through an index by name: a scan of the list per turn was turns x speakers (80,000 speakers:
  // 26 s). "main", pushed without it, is looked up in the list once.
  int SpeakerIndex(const std::string& name) {
    SpeakerIndexCatchUp();
    auto [it, added] = speaker_index_.emplace(name, static_cast<int>(script_.speakers.size()));
    if (added) script_.speakers.push_back(name);
    return it->second;
  }

  bool SpeakerKnown(const std::string& name) {
    SpeakerIndexCatchUp();
    return speaker_index_.count(name) > 0;
  }

  void SpeakerIndexCatchUp() {
    for (size_t i = speaker_index_.size(); i < script_.speakers.size(); ++i)
      speaker_index_.emplace(script_.speakers[i], static_cast<int>(i));
  }

  void Word(antlr4::Token* token) { Word(token, TextOf(token), RangeOf(token, token)); }

  void Word(antlr4::Token*, std::string text, SourceRange range) {
    StartTurnIfBlank();
    SpeechToken w;
    w.kind = SpeechToken::Kind::Word;
    w.text = std::move(text);
    w.range = range;
    script_.speech.push_back(std::move(w));
    script_.word_turn.push_back(turn_);
    int index = word_count_++;
    for (int e : pending_points_) script_.emblems[static_cast<size_t>(e)].next_word = index;
    pending_points_.clear();
    for (int e : open_spans_) {
      EmblemUse& span = script_.emblems[static_cast<size_t>(e)];
      if (span.first_word < 0) span.first_word = index;
      span.last_word = index;
    }
    saw_text_in_turn_ = true;
    script_.has_dialogue = true;
  }

  void TextItem(MienParser::TextItemContext* ctx, bool top_level) {
    antlr4::Token* token = ctx->getStart();
    // The alternatives differ in their first token (see Element), so its type names the one taken.
    const size_t type = token->getType();
    if (top_level && open_spans_.empty()) {
      if (type == MienLexer::WORD && !line_has_content_) LookalikeTag(token->getTokenIndex());
      if (type == MienLexer::PUNCT && (!line_has_content_ || after_tag_) && TextOf(token) == "(")
        StageDirection(token->getTokenIndex());
    }
    after_tag_ = false;
    if (type == MienLexer::SPEAKER) {
      if (top_level && !line_has_content_ && open_spans_.empty()) {
        std::string name = TextOf(token);
        name.pop_back();  // the ':'
        blank_pending_ = false;
        NewTurn(SpeakerIndex(name), RangeOf(token, token));
        line_has_content_ = true;
        after_tag_ = true;
        script_.has_dialogue = true;
        return;
      }
      if (!line_has_content_ && !open_spans_.empty()) {
        // "ANNA: {smile: Hi." then "BEN: Hi.}": a speaker tag at the start of a line inside an
        // open span is a turn, not words; the span was meant to close before it.
        const EmblemUse& open = script_.emblems[static_cast<size_t>(open_spans_.front())];
        std::string name = TextOf(token);
        name.pop_back();
        Diagnostic& d = Report(
            DiagKind::UnclosedEmblem, RangeOf(token, token),
            fmt::format("{}'s turn starts while a span is still open; close the span with '}}' before it", name));
        d.notes.push_back(
            {SourceRange{open.range.file, open.range.begin, open.range.begin + 1}, "the span opened here"});
        blank_pending_ = false;
        NewTurn(SpeakerIndex(name), RangeOf(token, token));
        line_has_content_ = true;
        return;
      }
      // Mid-line "OK:" is just a word and a colon.
      std::string text = TextOf(token);
      SourceRange range = RangeOf(token, token);
      Word(token, text.substr(0, text.size() - 1), SourceRange{range.file, range.begin, range.end - 1});
      SpeechToken pause;
      pause.kind = SpeechToken::Kind::Pause;
      pause.text = ":";
      pause.range = SourceRange{range.file, range.end - 1, range.end};
      script_.speech.push_back(std::move(pause));
    } else if (type == MienLexer::WORD) {
      Word(token);
    } else if (type == MienLexer::PUNCT) {
      std::string p = TextOf(token);
      if (IsPausePunct(p) && !(p == "." && AfterAbbreviation(token->getTokenIndex()))) {
        SpeechToken pause;
        pause.kind = SpeechToken::Kind::Pause;
        pause.text = p;
        pause.range = RangeOf(token, token);
        script_.speech.push_back(std::move(pause));
        // "so [question_brows]?": a point before the end of its sentence belongs to that sentence,
        // not to the first word of the next one.
        if (p == "." || p == "!" || p == "?" || p == "\u2026") pending_points_.clear();
      }
      script_.has_dialogue = true;
    } else if (type == MienLexer::ESCAPE) {
      script_.has_dialogue = true;
    } else if (type == MienLexer::EMOTICON && IsWordToken(token->getTokenIndex(), -1) &&
               IsWordToken(token->getTokenIndex(), +1)) {
      // "note:(1)", "10:30" style text: glued to words on both sides it is punctuation, not a face.
      // Glued on one side only ("Great x:D thanks") it is still the face the writer typed.
      script_.has_dialogue = true;
    } else if (type == MienLexer::EMOTICON) {
      StartTurnIfBlank();
      EmblemUse use;
      use.form = EmblemUse::Form::Emoticon;
      use.refs.push_back(ValueToken{ValueToken::Kind::String, TextOf(token), RangeOf(token, token)});
      use.range = RangeOf(token, token);
      Attach(std::move(use), /*is_point=*/true);
      script_.has_dialogue = true;
    } else if (auto* point = type == MienLexer::LBRACK ? ctx->pointEmblem() : nullptr) {
      StartTurnIfBlank();
      EmblemUse use;
      use.form = EmblemUse::Form::Point;
      use.range = RangeOf(point);
      Body(point->emblemBody(), use);
      use.malformed = Missing(point->RBRACK());
      use.splits_word = IsWordToken(point->getStart()->getTokenIndex(), -1) && point->RBRACK() &&
                        IsWordToken(point->RBRACK()->getSymbol()->getTokenIndex(), +1);
      Attach(std::move(use), true);
      script_.has_dialogue = true;
    } else if (auto* span = type == MienLexer::LBRACE ? ctx->span() : nullptr) {
      StartTurnIfBlank();
      EmblemUse use;
      use.form = EmblemUse::Form::Span;
      use.range = RangeOf(span->LBRACE()->getSymbol(), span->COLON() ? span->COLON()->getSymbol() : span->getStart());
      use.span_range = RangeOf(span);
      Body(span->emblemBody(), use);
      use.malformed = Missing(span->COLON()) || Missing(span->RBRACE());
      int index = Attach(std::move(use), false);
      open_spans_.push_back(index);
      for (auto* item : span->spanItem()) {
        size_t first = item->getStart()->getType();
        if (first == MienLexer::NEWLINE && item->NEWLINE()) Newline(item->NEWLINE()->getSymbol());
        else if (first == MienLexer::STRAY_RBRACK && item->STRAY_RBRACK()) Stray(item->getStart());
        else if (auto* t = item->textItem()) TextItem(t, false);
        else if (item->NEWLINE()) Newline(item->NEWLINE()->getSymbol());
        else if (item->STRAY_RBRACK()) Stray(item->getStart());
      }
      open_spans_.pop_back();
      script_.has_dialogue = true;
    }
    if (top_level) line_has_content_ = true;
    else line_has_content_ = true;
  }

  // "Anna:" or "MARY JANE:" first on a line: names with a colon, remembered until every speaker
  // is known (a writer's "Anna:" is a look-alike of ANNA: only if ANNA speaks somewhere).
  void LookalikeTag(size_t index) {
    std::vector<std::string> words;
    size_t i = index;
    for (int n = 0; n < 4 && i < tokens_.size(); ++n) {
      antlr4::Token* t = tokens_.get(i);
      // "MARY JANE:": the last name and its colon lex as one (mid-line) speaker tag.
      if (t->getType() == MienLexer::SPEAKER && n > 0) {
        std::string name = TextOf(t);
        name.pop_back();
        words.push_back(name);
        lookalikes_.push_back({words, RangeOf(tokens_.get(index), t)});
        return;
      }
      if (t->getType() != MienLexer::WORD) return;
      words.push_back(TextOf(t));
      antlr4::Token* next = i + 1 < tokens_.size() ? tokens_.get(i + 1) : nullptr;
      if (!next) return;
      if (next->getType() == MienLexer::PUNCT && TextOf(next) == ":") {
        lookalikes_.push_back({words, RangeOf(tokens_.get(index), next)});
        return;
      }
      if (next->getType() != MienLexer::WS || TextOf(next) != " ") return;
      i += 2;
    }
  }

  void ReportLookalikes() {
    for (const auto& [words, range] : lookalikes_) {
      std::string tag;
      bool upper = true;
      for (const std::string& w : words) {
        tag += (tag.empty() ? "" : "_") + w;
        for (char c : w) upper &= !std::islower(static_cast<unsigned char>(c));
      }
      std::string written = source_.substr(range.begin, range.end - range.begin);
      std::string folded = tag;
      for (char& c : folded) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      bool speaks = SpeakerKnown(folded);
      bool valid = !folded.empty() && std::isupper(static_cast<unsigned char>(folded[0])) &&
                   folded.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") == std::string::npos;
      if (!valid || !(speaks || (upper && words.size() > 1))) continue;
      Diagnostic& d = Report(
          DiagKind::SpeakerLookalike, range,
          fmt::format("'{}' looks like a speaker tag, but a tag is one word in capitals, so these words are spoken; "
                      "write '{}:' to start {}'s turn",
                      written, folded, folded));
      d.fix = FixIt{range, folded + ":"};
    }
  }

  // "(sighs)" first on a line or right after a speaker tag: a screenplay's stage direction, which
  // a Mien script would speak aloud.
  void StageDirection(size_t index) {
    size_t i = index + 1;
    std::string inner;
    int words = 0;
    for (; i < tokens_.size(); ++i) {
      antlr4::Token* t = tokens_.get(i);
      size_t type = t->getType();
      if (type == MienLexer::WORD) {
        ++words;
        inner += TextOf(t);
      } else if (type == MienLexer::WS) {
        inner += " ";
      } else if (type == MienLexer::PUNCT && TextOf(t) == ")") {
        break;
      } else if (!(type == MienLexer::PUNCT && (TextOf(t) == "," || TextOf(t) == "'"))) {
        return;
      }
      if (words > 6) return;
    }
    if (i >= tokens_.size() || words == 0) return;
    Report(DiagKind::StageDirection, RangeOf(tokens_.get(index), tokens_.get(i)),
           fmt::format("'({})' reads as a stage direction, but a script speaks every word of its dialogue; "
                       "write the expression as an emblem ('mien dict search {}' finds one) or put the "
                       "direction in a comment (# {})",
                       inner, inner, inner));
  }

  // Absent, or conjured by error recovery ("missing ']'"): such tokens have no position.
  static bool Missing(antlr4::tree::TerminalNode* node) {
    return node == nullptr || node->getSymbol()->getStartIndex() == static_cast<size_t>(-1);
  }

  // Is the token before `index` a word like "e.g", "Mr" or "etc" that owns the dot that follows it?
  bool AfterAbbreviation(size_t index) const {
    if (index == 0 || !IsWordToken(index, -1)) return false;
    std::string word = TextOf(tokens_.get(index - 1));
    for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    static const char* kAbbreviations[] = {"e.g", "i.e",  "etc", "mr", "mrs", "ms",
                                           "dr",  "prof", "vs",  "cf", "st",  "approx"};
    for (const char* a : kAbbreviations) {
      if (word == a) return true;
    }
    return false;
  }

  // Is the token next to `index` (direction -1 before, +1 after, any channel) a word?
  bool IsWordToken(size_t index, int direction) const {
    if (direction < 0 && index == 0) return false;
    size_t neighbour = direction < 0 ? index - 1 : index + 1;
    if (neighbour >= tokens_.size()) return false;
    auto* t = tokens_.get(neighbour);
    return t->getType() == MienLexer::WORD;
  }

  void Body(MienParser::EmblemBodyContext* body, EmblemUse& use) {
    if (!body) return;
    for (auto* ref : body->emblemRef()) use.refs.push_back(Value(ref->getStart()));
    for (auto* m : body->modifier()) {
      RawModifier mod;
      mod.range = RangeOf(m);
      if (m->EQ()) {
        mod.key = TextOf(m->IDENT()->getSymbol());
        mod.key_range = RangeOf(m->IDENT());
      }
      if (m->value()) mod.value = Value(m->value()->getStart());
      use.modifiers.push_back(std::move(mod));
    }
  }

  int Attach(EmblemUse use, bool is_point) {
    use.speaker = current_speaker_;
    use.turn = turn_;
    use.depth = static_cast<int>(open_spans_.size());
    use.words_before = word_count_;
    use.prev_word =
        word_count_ > 0 && !script_.word_turn.empty() && script_.word_turn.back() == turn_ ? word_count_ - 1 : -1;
    script_.emblems.push_back(std::move(use));
    int index = static_cast<int>(script_.emblems.size() - 1);
    if (is_point) pending_points_.push_back(index);
    return index;
  }

  // Every diagnostic of the front end counts against one cap per file (ParseLimits): 200,000 stray
  // brackets give 100 errors and one N0008, not 200,000 lines.
  Diagnostic& Report(DiagKind kind, SourceRange range, std::string message) {
    if (++reported_ > cap_) {
      scratch_ = Diagnostic{kind, Severity::Ignored, range, {}, {}, {}, {}};
      return scratch_;
    }
    return diagnostics_.Emit(kind, range, std::move(message));
  }

  Script& script_;
  // Bookkeeping of SpeakerIndex: each of script_.speakers by name (the size tells how many are in).
  std::unordered_map<std::string, int> speaker_index_;
  Diagnostics& diagnostics_;
  const OffsetMap& offsets_;
  antlr4::CommonTokenStream& tokens_;
  const std::string& source_;
  int current_speaker_ = 0;
  int turn_ = 0;
  int word_count_ = 0;
  bool line_has_content_ = false;
  bool blank_pending_ = false;
  bool saw_text_in_turn_ = false;
  bool turn_started_ = false;
  bool after_tag_ = false;  // The previous text item was a speaker tag.
  std::vector<int> pending_points_;
  std::vector<int> open_spans_;
  std::vector<std::pair<std::vector<std::string>, SourceRange>> lookalikes_;
  int& reported_;
  int cap_;
  Diagnostic scratch_;
};

// Reads "# mien: ignore CODE, CODE" pragmas from the comment channel.
void CollectPragmas(antlr4::CommonTokenStream& tokens, const OffsetMap& offsets, Script& script,
                    const SourceFile& file) {
  for (antlr4::Token* token : tokens.getTokens()) {
    if (token->getType() != MienLexer::PRAGMA) continue;
    std::string text = token->getText();
    Pragma pragma;
    pragma.range = {script.file, offsets.Byte(token->getStartIndex()), offsets.Byte(token->getStopIndex() + 1)};
    pragma.line = file.Locate(pragma.range.begin).line;
    size_t at = text.find("ignore");
    if (at == std::string::npos) continue;
    std::string codes = text.substr(at + 6);
    std::string current;
    for (char c : codes + ",") {
      if (c == ',' || c == ' ' || c == '\t') {
        if (!current.empty()) pragma.codes.push_back(current);
        current.clear();
      } else {
        current += c;
      }
    }
    script.pragmas.push_back(std::move(pragma));
  }
}

// How many tokens of the kinds the AST keeps, so its vectors are allocated once.
struct TokenCounts {
  size_t words = 0;   // WORD and SPEAKER (a mid-line "OK:" is a word too).
  size_t speech = 0;  // Words, punctuation and newlines (turn breaks).
  size_t emblems = 0;
};

// Checks limits on the token stream before the (recursive) parser sees it, counting as it goes.
bool WithinLimits(antlr4::CommonTokenStream& tokens, const OffsetMap& offsets, FileId file, const ParseLimits& limits,
                  Diagnostics& diagnostics, TokenCounts& counts) {
  int depth = 0, emblems = 0;
  for (antlr4::Token* token : tokens.getTokens()) {
    size_t type = token->getType();
    if (type == MienLexer::WORD || type == MienLexer::SPEAKER) ++counts.words;
    if (type == MienLexer::WORD || type == MienLexer::SPEAKER || type == MienLexer::PUNCT || type == MienLexer::NEWLINE)
      ++counts.speech;
    if (type == MienLexer::LBRACE) {
      if (++depth > limits.max_nesting) {
        uint32_t at = offsets.Byte(token->getStartIndex());
        diagnostics.Emit(DiagKind::NestingTooDeep, {file, at, at + 1},
                         fmt::format("spans are nested more than {} deep", limits.max_nesting));
        return false;
      }
    } else if (type == MienLexer::RBRACE) {
      depth = std::max(0, depth - 1);
    }
    if (type == MienLexer::LBRACE || type == MienLexer::LBRACK || type == MienLexer::EMOTICON) {
      if (++emblems > limits.max_emblems) {
        uint32_t at = offsets.Byte(token->getStartIndex());
        diagnostics.Emit(DiagKind::TooManyEmblems, {file, at, at + 1},
                         fmt::format("the file has more than {} emblems", limits.max_emblems));
        return false;
      }
    }
  }
  counts.emblems = static_cast<size_t>(emblems);
  return true;
}

}  // namespace

size_t ParseTreeOnlyForBenchmark(const std::string& text) {
  antlr4::ANTLRInputStream input(text);
  MienLexer lexer(&input);
  lexer.removeErrorListeners();
  antlr4::CommonTokenStream tokens(&lexer);
  tokens.fill();
  MienParser parser(&tokens);
  parser.removeErrorListeners();
  parser.file();
  return tokens.size();
}

Script Parse(FileId file_id, Diagnostics& diagnostics, const ParseLimits& limits) {
  Script script;
  script.file = file_id;
  const SourceFile& file = diagnostics.sources().file(file_id);
  const std::string& text = file.text();
  if (text.size() > limits.max_bytes) {
    diagnostics.Emit(DiagKind::InputTooLarge, {file_id, 0, 0},
                     fmt::format("the file has {} bytes; the limit is {}", text.size(), limits.max_bytes));
    script.parse_failed = true;
    return script;
  }
  // The ANTLR input stream throws on invalid UTF-8 (upstream #2036), so validate first.
  size_t bad = FindInvalidUtf8(text);
  if (bad != std::string_view::npos) {
    diagnostics.Emit(DiagKind::InvalidUtf8, {file_id, static_cast<uint32_t>(bad), static_cast<uint32_t>(bad + 1)},
                     fmt::format("invalid UTF-8 byte 0x{:02X}", static_cast<unsigned char>(text[bad])));
    script.parse_failed = true;
    return script;
  }
  if (size_t nul = text.find('\0'); nul != std::string::npos) {
    diagnostics.Emit(DiagKind::NulByte, {file_id, static_cast<uint32_t>(nul), static_cast<uint32_t>(nul + 1)},
                     "the file contains a NUL byte; is it a text file?");
    script.parse_failed = true;
    return script;
  }
  OffsetMap offsets(text);
  antlr4::ANTLRInputStream input(text);
  MienLexer lexer(&input);
  lexer.removeErrorListeners();  // Every character has a token rule, so the lexer cannot fail.
  antlr4::CommonTokenStream tokens(&lexer);
  tokens.fill();
  TokenCounts counts;
  if (!WithinLimits(tokens, offsets, file_id, limits, diagnostics, counts)) {
    script.parse_failed = true;
    return script;
  }
  MienParser parser(&tokens);
  ErrorListener listener(file_id, diagnostics, offsets, limits.max_syntax_errors);
  parser.removeErrorListeners();
  parser.addErrorListener(&listener);
  MienParser::FileContext* tree = parser.file();
  listener.Flush();

  script.speech.reserve(counts.speech);
  script.word_turn.reserve(counts.words);
  script.emblems.reserve(counts.emblems);
  // The parser's errors and the AST builder's share the cap: `reported` counts both.
  int reported = listener.count();
  AstBuilder builder(script, diagnostics, offsets, tokens, reported, limits.max_syntax_errors);
  builder.Build(tree);
  int beyond = reported - limits.max_syntax_errors;
  if (beyond > 0) {
    diagnostics.Emit(DiagKind::TooManyErrors, {file_id, 0, 0},
                     fmt::format("{} more syntax errors and warnings were not reported (the limit is {} per file)",
                                 beyond, limits.max_syntax_errors));
  }
  CollectPragmas(tokens, offsets, script, file);
  return script;
}

}  // namespace mien
