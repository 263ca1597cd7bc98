// SPDX-License-Identifier: Apache-2.0
// The PEGTL grammar of .mpg (frontend/). Rules only: actions are in parser.cpp, error messages in
// parser_errors.hpp. Tokens carry their trailing padding (white space and comments).
#pragma once

#include <string_view>
#include <tao/pegtl.hpp>
#include <tao/pegtl/contrib/analyze_traits.hpp>

#include "ir/names.hpp"

namespace mpg::frontend::peg {

using namespace tao::pegtl;

// NOLINTBEGIN(readability-identifier-naming): PEGTL rules, actions and controls are snake_case
// clang-format off
struct line_comment : seq<two<'/'>, star<not_one<'\n'>>> {};
struct block_comment_end : until<string<'*', '/'>> {};
struct block_comment : seq<string<'/', '*'>, must<block_comment_end>> {};
struct comment : sor<line_comment, block_comment> {};
struct ws : star<sor<one<' ', '\t', '\r', '\n', '\f', '\v'>, comment>> {};

template<typename R> struct tok : seq<R, ws> {};

struct ident_first : ranges<'a', 'z', 'A', 'Z', '_'> {};
struct ident_other : ranges<'a', 'z', 'A', 'Z', '0', '9', '_'> {};
template<typename Key> struct key : seq<Key, not_at<ident_other>> {};

struct kw_grammar : key<TAO_PEGTL_STRING("grammar")> {};
struct kw_module : key<TAO_PEGTL_STRING("module")> {};
struct kw_use : key<TAO_PEGTL_STRING("use")> {};
struct kw_library : key<TAO_PEGTL_STRING("library")> {};
struct kw_terminal : key<TAO_PEGTL_STRING("terminal")> {};
struct kw_nonterminal : key<TAO_PEGTL_STRING("nonterminal")> {};
struct kw_attributes : key<TAO_PEGTL_STRING("attributes")> {};
struct kw_inherited : key<TAO_PEGTL_STRING("inherited")> {};
struct kw_synthesized : key<TAO_PEGTL_STRING("synthesized")> {};
struct kw_threaded : key<TAO_PEGTL_STRING("threaded")> {};
struct kw_extern : key<TAO_PEGTL_STRING("extern")> {};
struct kw_inout : key<TAO_PEGTL_STRING("inout")> {};
struct kw_start : key<TAO_PEGTL_STRING("start")> {};
struct kw_scheme : key<TAO_PEGTL_STRING("scheme")> {};
struct kw_assert : key<TAO_PEGTL_STRING("assert")> {};
struct kw_for : key<TAO_PEGTL_STRING("for")> {};
struct kw_in : key<TAO_PEGTL_STRING("in")> {};
struct kw_let : key<TAO_PEGTL_STRING("let")> {};
struct kw_true : key<TAO_PEGTL_STRING("true")> {};
struct kw_false : key<TAO_PEGTL_STRING("false")> {};
struct kw_and : key<TAO_PEGTL_STRING("and")> {};
struct kw_or : key<TAO_PEGTL_STRING("or")> {};
struct kw_not : key<TAO_PEGTL_STRING("not")> {};
struct kw_if : key<TAO_PEGTL_STRING("if")> {};
struct kw_then : key<TAO_PEGTL_STRING("then")> {};
struct kw_else : key<TAO_PEGTL_STRING("else")> {};

// An identifier that is not a keyword. Written as a custom rule: scanning the word once and then
// looking it up is several times faster than trying every keyword at every identifier.
bool is_keyword(std::string_view word) noexcept;
struct identifier {
  using rule_t = identifier;
  using subs_t = empty_list;
  static constexpr bool first(char c) noexcept {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
  }
  static constexpr bool other(char c) noexcept { return first(c) || (c >= '0' && c <= '9'); }
  template <typename ParseInput>
  [[nodiscard]] static bool match(ParseInput& in) noexcept(noexcept(in.size(0))) {
    const std::size_t available = in.size(64);
    if (available == 0 || !first(in.peek_char())) return false;
    std::size_t n = 1;
    while (other(n < in.size(n + 1) ? in.peek_char(n) : '\0')) ++n;
    if (is_keyword(std::string_view(in.current(), n))) return false;
    in.bump(n);
    return true;
  }
};

// A quoted symbol name ('pick-far', 'for'): any name that is not an identifier, or is a keyword.
// Escapes \' and \\; no line break or control character (ir/names.hpp writes the same form).
struct quote_escape : seq<one<'\\'>, must<one<'\'', '\\'>>> {};
struct quoted_char : sor<quote_escape, seq<not_at<one<'\'', '\\', '\x7f'>>, not_range<'\0', '\x1f'>>> {};
struct quote_close : one<'\''> {};
struct quoted_body : seq<plus<quoted_char>, must<quote_close>> {};
struct quoted_name : seq<one<'\''>, must<quoted_body>> {};
struct symbol_name : sor<quoted_name, identifier> {};

// Punctuation.
struct arrow : tok<string<'-', '>'>> {};
struct bar : tok<one<'|'>> {};
struct comma : tok<one<','>> {};
struct colon : tok<one<':'>> {};
struct semi : tok<one<';'>> {};
struct lbrace : tok<one<'{'>> {};
struct rbrace : tok<one<'}'>> {};
struct lparen : tok<one<'('>> {};
struct rparen : tok<one<')'>> {};
struct lbracket : tok<one<'['>> {};
struct rbracket : tok<one<']'>> {};
struct langle : tok<one<'<'>> {};
struct rangle : tok<one<'>'>> {};
struct assign_op : tok<seq<one<'='>, not_at<one<'='>>>> {};

// Literals.
struct digits : plus<digit> {};
struct fraction : seq<one<'.'>, digits> {};
struct exponent : seq<one<'e', 'E'>, opt<one<'+', '-'>>, must<digits>> {};
struct number_literal : seq<digits, opt<fraction>, opt<exponent>> {};
struct escape : seq<one<'\\'>, must<one<'"', '\\', 'n', 't'>>> {};
struct string_char : sor<escape, seq<not_at<one<'"'>>, not_at<one<'\n'>>, any>> {};
struct string_body : seq<star<string_char>, must<one<'"'>>> {};
struct string_literal : seq<one<'"'>, must<string_body>> {};

// Types.
struct type;
struct type_name : sor<kw_terminal, kw_nonterminal, identifier> {};
struct type_args : seq<langle, must<type>, must<rangle>> {};
struct type : seq<tok<type_name>, opt<type_args>> {};

// Expressions, lowest precedence first. `expr` is the nesting point whose depth is limited.
struct expr;
struct expr_list_end : sor<rbracket, seq<list<expr, comma>, opt<comma>, must<rbracket>>> {};
struct list_open : lbracket {};
struct list_literal : seq<list_open, must<expr_list_end>> {};
struct map_entry : seq<expr, must<colon>, must<expr>> {};
struct map_end : sor<rbrace, seq<list<map_entry, comma>, opt<comma>, must<rbrace>>> {};
struct map_open : lbrace {};
struct map_literal : seq<map_open, must<map_end>> {};
struct paren_end : seq<expr, must<rparen>> {};
struct paren_expr : seq<lparen, must<paren_end>> {};
struct call_open : lparen {};
struct call_end : sor<rparen, seq<list<expr, comma>, must<rparen>>> {};
struct call_args : seq<call_open, must<call_end>> {};
struct name_expr : symbol_name {};
struct call_or_name : seq<tok<name_expr>, opt<call_args>> {};
struct number_expr : tok<number_literal> {};
struct string_expr : tok<string_literal> {};
struct true_expr : tok<kw_true> {};
struct false_expr : tok<kw_false> {};
struct primary : sor<number_expr, string_expr, true_expr, false_expr, list_literal, map_literal,
                     paren_expr, call_or_name> {};
struct member_name : identifier {};
struct member : seq<tok<one<'.'>>, must<tok<member_name>>> {};
struct index_end : seq<expr, must<rbracket>> {};
struct index : seq<lbracket, must<index_end>> {};
struct postfix : seq<primary, star<sor<member, index>>> {};
struct neg_op : tok<seq<one<'-'>, not_at<one<'>'>>>> {};
struct unary;
struct neg_expr : seq<neg_op, must<unary>> {};
struct unary : sor<neg_expr, postfix> {};
struct mul_op : tok<one<'*', '/', '%'>> {};
struct mul_tail : seq<mul_op, must<unary>> {};
struct mul_expr : seq<unary, star<mul_tail>> {};
struct add_op : tok<sor<one<'+'>, seq<one<'-'>, not_at<one<'>'>>>>> {};
struct add_tail : seq<add_op, must<mul_expr>> {};
struct add_expr : seq<mul_expr, star<add_tail>> {};
struct cmp_op : tok<sor<string<'=', '='>, string<'!', '='>, string<'<', '='>, string<'>', '='>,
                        one<'<'>, one<'>'>, kw_in, seq<kw_not, ws, kw_in>>> {};
struct cmp_tail : seq<cmp_op, must<add_expr>> {};
struct cmp_expr : seq<add_expr, opt<cmp_tail>> {};
struct not_expr;
struct not_op : tok<kw_not> {};
struct not_apply : seq<not_op, must<not_expr>> {};
struct not_expr : sor<not_apply, cmp_expr> {};
struct and_tail : seq<tok<kw_and>, must<not_expr>> {};
struct and_expr : seq<not_expr, star<and_tail>> {};
struct or_tail : seq<tok<kw_or>, must<and_expr>> {};
struct or_expr : seq<and_expr, star<or_tail>> {};
// `if C then A else B`, the loosest: each part is a whole `expr` (counted for the depth limit).
struct cond_test : seq<expr> {};
struct cond_then : seq<expr> {};
struct cond_else : seq<expr> {};
struct cond_expr : seq<tok<kw_if>, must<cond_test>, must<tok<kw_then>>, must<cond_then>,
                       must<tok<kw_else>>, must<cond_else>> {};
struct expr : sor<cond_expr, or_expr> {};

// Statements.
struct block_body;
struct block;
struct block_open : lbrace {};
struct stmt_expr : expr {};
struct assign_value : expr {};
struct assign_or_expr : seq<stmt_expr, opt<assign_op, must<assign_value>>> {};
struct assert_value : expr {};
struct assert_stmt : seq<tok<kw_assert>, opt<colon>, must<assert_value>> {};
struct let_name : identifier {};
struct let_value : expr {};
struct let_stmt : seq<tok<kw_let>, must<tok<let_name>>, must<assign_op>, must<let_value>> {};
struct for_name : identifier {};
struct for_list : expr {};
struct for_body : seq<block_open, must<block_body>> {};
struct for_stmt : seq<tok<kw_for>, opt<colon>, must<tok<for_name>>, must<tok<kw_in>>,
                      must<for_list>, must<for_body>> {};
struct statement : sor<assert_stmt, let_stmt, for_stmt, assign_or_expr> {};
struct block_close : rbrace {};
struct block_body : seq<star<sor<semi, statement>>, must<block_close>> {};
struct block : seq<block_open, must<block_body>> {};

// Parameters (of externs, start symbols and start schemes).
struct param_inout : tok<kw_inout> {};
struct param_name : identifier {};
struct param_default : expr {};
struct param : seq<opt<param_inout>, tok<param_name>, must<colon>, must<type>,
                   opt<assign_op, must<param_default>>> {};
struct params_end : sor<rparen, seq<list<param, comma>, must<rparen>>> {};
struct params : seq<lparen, must<params_end>> {};

// Items.
struct header_name : identifier {};
struct grammar_header : seq<tok<kw_grammar>, must<tok<header_name>>> {};
struct module_header : seq<tok<kw_module>, must<tok<header_name>>> {};
struct header : sor<grammar_header, module_header> {};

struct use_name : identifier {};
struct use_item : seq<tok<kw_use>, must<tok<use_name>>> {};
struct library_path : string_literal {};
struct library_item : seq<tok<kw_library>, must<tok<library_path>>> {};

struct terminal_name : symbol_name {};
struct terminal_value_name : identifier {};
struct terminal_value : seq<tok<terminal_value_name>, must<assign_op>, must<expr>> {};
struct terminal_values_end : seq<star<sor<semi, comma, terminal_value>>, must<rbrace>> {};
struct terminal_values : seq<lbrace, must<terminal_values_end>> {};
struct terminal_item : seq<tok<kw_terminal>, must<list<tok<terminal_name>, comma>>,
                           opt<terminal_values>> {};

struct attr_host : tok<kw_extern> {};
struct attr_kind : sor<kw_inherited, kw_synthesized, kw_threaded> {};
struct attr_name : identifier {};
struct attr_default : expr {};
struct attr_decl : seq<opt<attr_host>, tok<attr_kind>, must<tok<attr_name>>, must<colon>,
                       must<type>, opt<assign_op, must<attr_default>>> {};
struct attrs_all_terminals : tok<kw_terminal> {};
struct attrs_all_nonterminals : tok<kw_nonterminal> {};
struct attrs_symbol : symbol_name {};
struct attrs_target : sor<attrs_all_terminals, attrs_all_nonterminals,
                          list<tok<attrs_symbol>, comma>> {};
struct attrs_body : seq<star<sor<semi, attr_decl>>, must<rbrace>> {};
struct attributes_item : seq<tok<kw_attributes>, must<attrs_target>, must<lbrace>,
                             must<attrs_body>> {};

struct extern_name : identifier {};
struct extern_result : seq<arrow, must<type>> {};
struct extern_item : seq<tok<kw_extern>, must<tok<extern_name>>, must<params>,
                         opt<extern_result>> {};

struct start_name : symbol_name {};
struct start_block : block {};
struct start_item : seq<tok<kw_start>, must<tok<start_name>>, opt<params>, opt<start_block>> {};

struct scheme_var : identifier {};
struct scheme_lhs_var : identifier {};
struct scheme_terminal : tok<kw_terminal> {};
struct scheme_nonterminal : tok<kw_nonterminal> {};
struct scheme_start : tok<kw_start> {};
struct scheme_symbol_head : seq<sor<scheme_terminal, scheme_nonterminal>, must<tok<scheme_var>>,
                                must<tok<kw_in>>, must<tok<scheme_lhs_var>>> {};
struct scheme_start_head : seq<scheme_start, must<tok<scheme_var>>, opt<params>> {};
struct scheme_body : block {};
struct scheme_item : seq<tok<kw_scheme>, must<sor<scheme_symbol_head, scheme_start_head>>,
                         must<scheme_body>> {};

// Right-hand sides: items (symbols and parenthesised groups) with an optional postfix `?`, `+`
// or `*` and its probability `[p]`. A `(` that a name or another `(` follows opens a group;
// any other `(` is the alternative's probability `(p)`, so the two never compete.
struct rhs_symbol : seq<symbol_name, not_at<ws, string<'-', '>'>>> {};
struct probability_value : number_literal {};
struct probability : seq<lparen, must<tok<probability_value>>, must<rparen>> {};
struct repeat_op : one<'?', '+', '*'> {};
struct repeat_probability_value : number_literal {};
struct repeat_probability : seq<lbracket, must<tok<repeat_probability_value>>, must<rbracket>> {};
struct repeat_suffix : seq<tok<repeat_op>, opt<repeat_probability>> {};
struct rhs_item;
struct group_open : seq<lparen, at<sor<one<'\'', '('>, ident_first>>> {};
struct group_alt_open : success {};
struct group_alternative : seq<group_alt_open, plus<rhs_item>, opt<probability>> {};
struct group_close : rparen {};
struct group : seq<group_open, must<group_alternative>, star<bar, must<group_alternative>>,
                   must<group_close>> {};
struct item_primary : sor<group, tok<rhs_symbol>> {};
struct rhs_item : seq<item_primary, opt<repeat_suffix>> {};
struct alt_block : block {};
struct alt_open : success {};
struct alternative : seq<alt_open, plus<rhs_item>, opt<probability>, opt<alt_block>> {};
struct alt_start : bar {};
struct lhs_name : symbol_name {};
struct rule_item : seq<tok<lhs_name>, arrow, must<alternative>, star<alt_start, must<alternative>>> {};

struct item : sor<use_item, library_item, terminal_item, attributes_item, extern_item,
                  start_item, scheme_item, rule_item> {};
struct file : seq<ws, must<header>, star<item>, must<eof>> {};
// clang-format on
// NOLINTEND(readability-identifier-naming)

inline bool is_keyword(std::string_view word) noexcept {
  return ir::is_keyword(word);
}

}  // namespace mpg::frontend::peg

template <typename Name>
struct tao::pegtl::analyze_traits<Name, mpg::frontend::peg::identifier> : analyze_any_traits<> {};
