// SPDX-License-Identifier: Apache-2.0
// Messages of the grammar's error points (frontend/): every must<> in parser_grammar.hpp has one,
// or the parser does not compile.
#pragma once

#include "frontend/parser_grammar.hpp"

namespace mpg::frontend::peg {

// NOLINTBEGIN(readability-identifier-naming): PEGTL reads errors::message, raise_on_failure
struct errors {
  template <typename Rule>
  static constexpr const char* message = nullptr;
  // Only must<> raises: a rule with a message may still fail quietly where it is optional.
  template <typename Rule>
  static constexpr bool raise_on_failure = false;
};

// clang-format off
template<> inline constexpr auto errors::message<block_comment_end> = "unterminated block comment";
template<> inline constexpr auto errors::message<digits> = "expected digits in the exponent";
template<> inline constexpr auto errors::message<one<'"', '\\', 'n', 't'>> = "unknown escape sequence; expected \\\", \\\\, \\n or \\t";
template<> inline constexpr auto errors::message<one<'\'', '\\'>> = "unknown escape in a quoted name; expected \\' or \\\\";
template<> inline constexpr auto errors::message<quote_close> = "unterminated quoted name: expected ' before the end of the line";
template<> inline constexpr auto errors::message<quoted_body> = "expected a name and a closing ' ('' is empty, and a quoted name ends on its line)";
template<> inline constexpr auto errors::message<string_body> = "unterminated string literal";
template<> inline constexpr auto errors::message<one<'"'>> = "unterminated string literal";
template<> inline constexpr auto errors::message<type> = "expected a type (number, int, bool, string, point, list<T>, map<T>)";
template<> inline constexpr auto errors::message<rangle> = "expected '>' to close the type arguments";
template<> inline constexpr auto errors::message<expr_list_end> = "expected a list element or ']'";
template<> inline constexpr auto errors::message<rbracket> = "expected ']'";
template<> inline constexpr auto errors::message<colon> = "expected ':'";
template<> inline constexpr auto errors::message<expr> = "expected an expression";
template<> inline constexpr auto errors::message<map_end> = "expected a map entry 'key: value' or '}'";
template<> inline constexpr auto errors::message<rbrace> = "expected '}'";
template<> inline constexpr auto errors::message<paren_end> = "expected an expression after '('";
template<> inline constexpr auto errors::message<rparen> = "expected ')'";
template<> inline constexpr auto errors::message<call_end> = "expected an argument or ')'";
template<> inline constexpr auto errors::message<tok<member_name>> = "expected an attribute name after '.'";
template<> inline constexpr auto errors::message<index_end> = "expected an index expression after '['";
template<> inline constexpr auto errors::message<unary> = "expected an operand";
template<> inline constexpr auto errors::message<mul_expr> = "expected an operand";
template<> inline constexpr auto errors::message<add_expr> = "expected an operand";
template<> inline constexpr auto errors::message<not_expr> = "expected an operand";
template<> inline constexpr auto errors::message<and_expr> = "expected an operand";
template<> inline constexpr auto errors::message<cond_test> = "expected a condition after 'if'";
template<> inline constexpr auto errors::message<tok<kw_then>> = "expected 'then' after the condition of 'if' ('if C then A else B' is an expression: there is no if statement)";
template<> inline constexpr auto errors::message<cond_then> = "expected a value after 'then'";
template<> inline constexpr auto errors::message<tok<kw_else>> = "expected 'else': a conditional expression has both branches";
template<> inline constexpr auto errors::message<cond_else> = "expected a value after 'else'";
template<> inline constexpr auto errors::message<assign_value> = "expected an expression after '='";
template<> inline constexpr auto errors::message<assert_value> = "expected a condition after 'assert'";
template<> inline constexpr auto errors::message<tok<let_name>> = "expected a variable name after 'let'";
template<> inline constexpr auto errors::message<assign_op> = "expected '='";
template<> inline constexpr auto errors::message<let_value> = "expected an expression after '='";
template<> inline constexpr auto errors::message<tok<for_name>> = "expected a loop variable after 'for'";
template<> inline constexpr auto errors::message<tok<kw_in>> = "expected 'in'";
template<> inline constexpr auto errors::message<for_list> = "expected the list to iterate over after 'in'";
template<> inline constexpr auto errors::message<for_body> = "expected '{' to start the loop body";
template<> inline constexpr auto errors::message<block_close> = "expected a statement or '}'";
template<> inline constexpr auto errors::message<block_body> = "expected a statement or '}'";
template<> inline constexpr auto errors::message<param_default> = "expected a default value after '='";
template<> inline constexpr auto errors::message<params_end> = "expected a parameter 'name: type' or ')'";
template<> inline constexpr auto errors::message<header> = "expected 'grammar NAME' (or 'module NAME') at the start of the file";
template<> inline constexpr auto errors::message<tok<header_name>> = "expected a name";
template<> inline constexpr auto errors::message<tok<use_name>> = "expected a module name after 'use'";
template<> inline constexpr auto errors::message<tok<library_path>> = "expected a quoted file name after 'library'";
template<> inline constexpr auto errors::message<list<tok<terminal_name>, comma>> = "expected a terminal name after 'terminal'";
template<> inline constexpr auto errors::message<terminal_values_end> = "expected 'attribute = value' or '}'";
template<> inline constexpr auto errors::message<tok<attr_name>> = "expected an attribute name";
template<> inline constexpr auto errors::message<attr_default> = "expected a default value after '='";
template<> inline constexpr auto errors::message<attrs_target> = "expected 'terminal', 'nonterminal' or symbol names after 'attributes'";
template<> inline constexpr auto errors::message<lbrace> = "expected '{'";
template<> inline constexpr auto errors::message<attrs_body> = "expected an attribute declaration 'inherited|synthesized|threaded NAME: TYPE' or '}'";
template<> inline constexpr auto errors::message<tok<extern_name>> = "expected a builtin name after 'extern'";
template<> inline constexpr auto errors::message<params> = "expected '(' and the parameter list";
template<> inline constexpr auto errors::message<tok<start_name>> = "expected the start symbol after 'start'";
template<> inline constexpr auto errors::message<sor<scheme_symbol_head, scheme_start_head>> = "expected 'terminal a in A', 'nonterminal B in A' or 'start S' after 'scheme'";
template<> inline constexpr auto errors::message<tok<scheme_var>> = "expected a name for the symbol the scheme applies to";
template<> inline constexpr auto errors::message<tok<scheme_lhs_var>> = "expected a name for the left-hand side after 'in'";
template<> inline constexpr auto errors::message<scheme_body> = "expected '{' to start the scheme body";
template<> inline constexpr auto errors::message<alternative> = "expected the symbols of a production";
template<> inline constexpr auto errors::message<tok<probability_value>> = "expected a probability such as (0.5)";
template<> inline constexpr auto errors::message<tok<repeat_probability_value>> = "expected a probability such as [0.5] after the repetition operator";
template<> inline constexpr auto errors::message<group_alternative> = "expected the symbols of an alternative of the group";
template<> inline constexpr auto errors::message<group_close> = "expected '|' or ')' to close the group";
template<> inline constexpr auto errors::message<eof> = "expected a declaration (use, library, terminal, attributes, extern, start, scheme) or a rule 'NAME -> …'";
// clang-format on
// NOLINTEND(readability-identifier-naming)

}  // namespace mpg::frontend::peg
