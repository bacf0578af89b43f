// The language features over one document version: the compiler's analysis (diagnostics,
// timeline) and, when a request needs it, the AST and the dictionary the document sees.
#pragma once

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "mien/base/diagnostic.h"
#include "mien/compiler/compile.h"
#include "mien/dictionary/loader.h"
#include "mien/syntax/ast.h"
#include "lsp_text.h"

namespace mien::lsp {

using nlohmann::json;

// An open document and what was computed for its current text.
struct Document {
  std::string uri, path, text;
  int version = 0;
  bool dirty = true;  // Its diagnostics were not published for this text yet.

  // The compiler's run over `text` (CompileText, the same call as `mien lint`).
  struct Analysis {
    std::unique_ptr<SourceManager> sources = std::make_unique<SourceManager>();
    std::unique_ptr<Diagnostics> diagnostics = std::make_unique<Diagnostics>(*sources);
    CompileResult result;
    FileId file = kNoFile;
  };
  // The AST and the dictionary (parse and LoadDictionaryFor), for completion, hover, definition.
  struct Knowledge {
    std::unique_ptr<SourceManager> sources = std::make_unique<SourceManager>();
    std::unique_ptr<Diagnostics> diagnostics = std::make_unique<Diagnostics>(*sources);
    Script script;
    LoadResult loaded;
    FileId file = kNoFile;
  };
  std::unique_ptr<Analysis> analysis;    // Null until asked for; reset by every change.
  std::unique_ptr<Knowledge> knowledge;  // Likewise.
  std::unique_ptr<LineIndex> index;      // Likewise.

  void Changed() {
    dirty = true;
    analysis.reset();
    knowledge.reset();
    index.reset();
  }
  const LineIndex& Index() {
    if (!index) index = std::make_unique<LineIndex>(text);
    return *index;
  }
};

// What the features need besides the document.
struct FeatureContext {
  ModuleSearchPath search;
  std::string explain_dir;  // Empty: no codeDescription links.
};

const Document::Analysis& Analyze(Document& doc, const FeatureContext& ctx);
const Document::Knowledge& Know(Document& doc, const FeatureContext& ctx);

// {"uri", "version", "diagnostics"} for textDocument/publishDiagnostics.
json PublishDiagnostics(Document& doc, const FeatureContext& ctx);

json Completion(Document& doc, const FeatureContext& ctx, Position at);
json Hover(Document& doc, const FeatureContext& ctx, Position at);
json Definition(Document& doc, const FeatureContext& ctx, Position at);
// Every use of the dictionary entry at `at` (an emblem, or the name of an @expression that `doc`
// defines) in the documents of `open`, which holds `doc`; with `include_declaration`, the
// entry's @expression first. An empty array when nothing at `at` names an entry.
json References(Document& doc, const std::vector<Document*>& open, const FeatureContext& ctx, Position at,
                bool include_declaration);
json DocumentSymbols(Document& doc, const FeatureContext& ctx);
json SemanticTokens(Document& doc, const FeatureContext& ctx);
json CodeActions(Document& doc, const FeatureContext& ctx, Position start, Position end);
// All edits of `mien fmt` (whole document) or those touching [start, end]; an empty array for a
// text with syntax errors.
json Formatting(Document& doc, bool ranged, Position start, Position end);

// The semantic token types, in the order the legend gives them.
json SemanticTokenLegend();

}  // namespace mien::lsp
