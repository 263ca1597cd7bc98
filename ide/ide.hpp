// SPDX-License-Identifier: Apache-2.0
// The analysis library behind `mpgc lsp` (ide/, above frontend/ and ir/): answers hover,
// definition, references, completion, rename, formatting, document symbols and semantic tokens
// for one .mpg buffer from the front end's own syntax trees, IR and source ranges. It speaks in
// byte offsets and SourceRanges; the LSP transport (tools/mpgc/lsp_*.cpp) converts positions.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ir/diagnostics.hpp"
#include "ir/expected.hpp"
#include "ir/program.hpp"
#include "ir/source.hpp"

namespace mpg::ide {

/// What a name refers to.
enum class EntityKind : std::uint8_t {
  Terminal,        ///< a primitive declared by `terminal`
  NonTerminal,     ///< a left-hand side of rules
  Attribute,       ///< one declaration in an `attributes` block
  Builtin,         ///< an intrinsic or an `extern` function
  Module,          ///< a `use`d stdlib module
  Parameter,       ///< a start or start-scheme parameter, or a builtin's parameter
  Local,           ///< a `let` or `for` variable
  SchemeVariable,  ///< `a`, `A`, `B`, `S` in a scheme header
};

/// One thing a name can refer to, with what hover shows about it.
struct Entity {
  EntityKind kind = EntityKind::NonTerminal;
  std::string name;
  SourceRange declaration;  ///< where it is declared (invalid for intrinsics)
  ir::AttrKind attr_kind = ir::AttrKind::Inherited;  ///< Attribute
  bool host = false;                                 ///< Attribute: `extern`
  std::string type;    ///< Attribute, Parameter, Local: the type as written (may be empty)
  std::string detail;  ///< Builtin: the signature; Attribute: which symbols it applies to
  std::string doc;     ///< the doc comment above the declaration, without `//`
};

/// One place where a name is written.
struct Occurrence {
  SourceRange range;
  std::uint32_t entity = 0;  ///< index into Analysis::entities()
  bool declaration = false;  ///< written where the entity is declared
};

/// A hover card: markdown text for the name under the cursor.
struct Hover {
  SourceRange range;
  std::string markdown;
};

enum class CompletionKind : std::uint8_t {
  Keyword,
  Terminal,
  NonTerminal,
  Attribute,
  Builtin,
  Module,
  Variable,
  Value
};

struct CompletionItem {
  std::string label;
  CompletionKind kind = CompletionKind::Keyword;
  std::string detail;  ///< one line: a signature, a type, a category
  std::string doc;     ///< markdown
};

/// Replace `range` of the buffer by `text`.
struct TextEdit {
  SourceRange range;
  std::string text;
};

enum class SymbolCategory : std::uint8_t {
  Grammar,
  Rule,
  Terminal,
  Attributes,
  Attribute,
  Builtin,
  Scheme,
  Start,
  Module
};

/// One entry of the outline (rules, terminals, attribute blocks, schemes).
struct DocumentSymbol {
  std::string name;
  std::string detail;
  SymbolCategory category = SymbolCategory::Rule;
  SourceRange range;      ///< the whole item
  SourceRange selection;  ///< its name
  std::vector<DocumentSymbol> children;
};

/// Token types of semantic highlighting, in the order of token_type_names().
enum class TokenType : std::uint8_t {
  Terminal,
  NonTerminal,
  Attribute,
  Builtin,
  Module,
  Parameter,
  Variable,
  SchemeVariable
};
/// Bit flags of semantic tokens, in the order of token_modifier_names().
enum TokenModifier : std::uint32_t {
  kDeclaration = 1u << 0,
  kInherited = 1u << 1,
  kSynthesized = 1u << 2,
  kThreaded = 1u << 3,
  kExtern = 1u << 4,
  kDefaultLibrary = 1u << 5,  ///< declared in a stdlib module or built in
};
/// LSP names of TokenType values, index = enum value.
const std::vector<std::string>& token_type_names();
/// LSP names of TokenModifier bits, index = bit number.
const std::vector<std::string>& token_modifier_names();

struct SemanticToken {
  SourceRange range;  ///< one line, in the main file
  TokenType type = TokenType::NonTerminal;
  std::uint32_t modifiers = 0;
};

struct AnalysisOptions {
  /// The buffer's path on disk (may be empty): `library "…"` resolves relative to its folder.
  std::string path;
  /// Load the grammar's ProMP library for hover and completion.
  bool load_library = true;
  /// Folders searched for `use NAME` after the buffer's own folder and before MPG_MODULE_PATH
  /// and the built-in modules, as `mpgc check --module-path` (frontend::module_search_path).
  std::vector<std::string> module_path = {};
};

/// The file id of the analysed buffer in Analysis::sources(); module files follow it.
inline constexpr FileId kMainFile = 0;

struct AnalysisData;

/// Everything known about one buffer. Built once per version of the text, then queried; building
/// never fails and never throws on bad input: a buffer with syntax errors keeps every top-level
/// item that parses, and semantic errors only cost the IR (formatting).
class Analysis {
 public:
  Analysis(const std::string& text, const AnalysisOptions& options);
  ~Analysis();
  Analysis(Analysis&&) noexcept;
  Analysis& operator=(Analysis&&) noexcept;

  /// The buffer (file kMainFile) and the stdlib modules it uses (named `<stdlib>/NAME.mpg`).
  [[nodiscard]] const SourceManager& sources() const;
  /// Every diagnostic of `mpgc check` for the buffer, plus library loading problems. Ranges may
  /// point into other files of diagnostic_sources().
  [[nodiscard]] const std::vector<Diagnostic>& diagnostics() const;
  /// The files the diagnostics' ranges refer to (file kMainFile is the buffer).
  [[nodiscard]] const SourceManager& diagnostic_sources() const;
  /// The checked program, when the buffer has no errors.
  [[nodiscard]] const ir::Program* program() const;
  /// False when syntax errors made the analysis skip parts of the buffer.
  [[nodiscard]] bool complete() const;

  [[nodiscard]] const std::vector<Entity>& entities() const;
  /// Every name occurrence of the buffer and of its modules, sorted by (file, begin).
  [[nodiscard]] const std::vector<Occurrence>& occurrences() const;
  /// The occurrence of file `file` that covers byte `offset` (or ends at it), or nullptr.
  [[nodiscard]] const Occurrence* occurrence_at(FileId file, std::uint32_t offset) const;

  [[nodiscard]] std::optional<Hover> hover(FileId file, std::uint32_t offset) const;
  /// Declarations of the name at `offset`: in the buffer, or in a module file.
  [[nodiscard]] std::vector<SourceRange> definition(FileId file, std::uint32_t offset) const;
  [[nodiscard]] std::vector<SourceRange> references(FileId file, std::uint32_t offset,
                                                    bool include_declaration) const;
  /// The range of the renamable name at `offset`, or an error saying why it cannot be renamed.
  [[nodiscard]] Expected<SourceRange> prepare_rename(std::uint32_t offset) const;
  /// Edits of the buffer that rename the non-terminal, terminal or attribute at `offset`.
  /// Refuses keywords, malformed names, names that clash and names declared in modules.
  [[nodiscard]] Expected<std::vector<TextEdit>> rename(std::uint32_t offset,
                                                       std::string_view new_name) const;
  [[nodiscard]] std::vector<CompletionItem> complete(std::uint32_t offset) const;
  /// The canonical text of the buffer (ir::print_mpg), or why it cannot be formatted.
  [[nodiscard]] Expected<std::string> format() const;
  [[nodiscard]] std::vector<DocumentSymbol> document_symbols() const;
  /// Semantic tokens of the buffer, sorted, one line each.
  [[nodiscard]] std::vector<SemanticToken> semantic_tokens() const;

  /// The module a file holds ("" for the buffer).
  [[nodiscard]] std::string module_name(FileId file) const;
  /// The file of a loaded module, or nullopt.
  [[nodiscard]] std::optional<FileId> module_file(std::string_view name) const;

 private:
  std::unique_ptr<AnalysisData> data_;
};

/// Whether `name` is a keyword of the language (cannot name a symbol or attribute).
bool is_keyword(std::string_view name);

}  // namespace mpg::ide
