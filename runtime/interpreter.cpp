// SPDX-License-Identifier: Apache-2.0
// The statement machine (runtime/interpreter.hpp): statements, expressions and builtin calls of
// one production in its frame; and the explanation of an unsatisfiable run, which evaluates the
// productions of a non-terminal from the same incoming attribute set, orders the result sets by
// seeded weighted sampling without replacement and backtracks chronologically.
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "runtime/builtins.hpp"
#include "runtime/interpreter.hpp"
#include "runtime/stack.hpp"
#include "runtime/targets.hpp"
#include "util/mix.hpp"

namespace mpg::runtime {

namespace {

/// splitmix64, the portable mixer shared by every stage.
constexpr std::uint64_t mix(std::uint64_t x) {
  return mix64(x);
}

std::string source_text(const SourceManager* sources, SourceRange r) {
  if (!sources || !r.valid() || r.file >= sources->size()) return {};
  const std::string& t = sources->file(r.file).text();
  if (r.end > t.size() || r.begin > r.end) return {};
  return t.substr(r.begin, r.end - r.begin);
}

/// Integer arithmetic without undefined behaviour: overflow, modulo by zero and the one
/// overflowing remainder (INT64_MIN % -1) are run-time errors at the operator (docs/language.md).
std::int64_t checked_int(Op op, std::int64_t a, std::int64_t b, SourceRange at) {
  std::int64_t r = 0;
  bool overflow = false;
  switch (op) {
    case Op::Add:
      overflow = __builtin_add_overflow(a, b, &r);
      break;
    case Op::Sub:
    case Op::Neg:
      overflow = __builtin_sub_overflow(a, b, &r);
      break;
    case Op::Mul:
      overflow = __builtin_mul_overflow(a, b, &r);
      break;
    case Op::Mod:
      if (b == 0) throw EvalError{"modulo by zero", at, true};
      // INT64_MIN % -1 is 0 mathematically, but the division behind it overflows (SIGFPE).
      r = b == -1 ? 0 : a % b;
      break;
    default:
      break;
  }
  if (overflow && op == Op::Neg)
    throw EvalError{fmt::format("integer overflow: -({}) does not fit in 64 bits", b), at, true};
  if (overflow)
    throw EvalError{fmt::format("integer overflow: {} {} {} does not fit in 64 bits", a,
                                op == Op::Add   ? "+"
                                : op == Op::Mul ? "*"
                                                : "-",
                                b),
                    at, true};
  return r;
}

}  // namespace

std::uint64_t child_position(std::uint64_t pos, std::uint32_t code, std::uint32_t occ) {
  return mix(mix(pos ^ (0x5851f42d4c957f2dULL * (code + 1))) ^ (occ + 1));
}

std::vector<ResultSet> Interpreter::evaluate(ir::SymbolId sym, const Value* incoming,
                                             std::uint64_t pos, int depth, Explanation* why) {
  const SymbolInfo& info = exe_.symbols[sym];
  if (depth > st_.limits.max_depth)
    throw EvalError{fmt::format("recursion depth budget of {} exceeded while evaluating '{}'{}",
                                st_.limits.max_depth, info.name, cycle_text(trace_)),
                    {}};
  char probe = 0;
  if (stack_base_ - reinterpret_cast<std::uintptr_t>(&probe) > stack_budget_)
    throw EvalError{fmt::format("the evaluation stack of {} KiB is exhausted at depth {} while "
                                "evaluating '{}' (lower --max-depth)",
                                stack_budget_ / 1024, depth, info.name),
                    {}};
  std::string key;
  bool memo = st_.memoise && !why && !st_.log;
  if (memo) {
    key.append(reinterpret_cast<const char*>(&pos), sizeof pos);
    key.append(reinterpret_cast<const char*>(&sym), sizeof sym);
    for (std::size_t k = 0; k < info.kinds.size(); ++k)
      if (info.kinds[k] != ir::AttrKind::Synthesized) encode(incoming[k], key);
    auto it = st_.memo.find(key);
    if (it != st_.memo.end()) {
      return it->second;
    }
  }
  struct Candidate {
    double key;
    std::size_t index;
    ResultSet set;
  };
  std::vector<Candidate> ok;
  std::uint64_t rng = mix(st_.seed ^ mix(pos));
  for (std::size_t i = 0; i < info.productions.size(); ++i) {
    std::uint32_t cid = info.productions[i];
    const Code& c = exe_.codes[cid];
    rng += 0x9e3779b97f4a7c15ULL;
    double u = (static_cast<double>(mix(rng) >> 11) + 0.5) * 0x1.0p-53;  // in (0, 1)
    Frame f = make_frame(c, incoming);
    std::vector<Failure> failures;
    log_event("enter", info.name, c, depth, nullptr);
    bool success = run_code(c, cid, f, pos, depth, why ? &failures : nullptr);
    log_event(success ? "producible" : "unproducible", info.name, c, depth, success ? &f : nullptr);
    if (success) {
      // Efraimidis-Spirakis: key u^(1/p), compared in logs; larger comes first.
      ok.push_back({std::log(u) / c.probability, i, result_of(cid, f)});
    } else if (why) {
      for (Failure& fl : failures) why->failures.push_back(std::move(fl));
    }
  }
  std::stable_sort(ok.begin(), ok.end(),
                   [](const Candidate& a, const Candidate& b) { return a.key > b.key; });
  std::vector<ResultSet> out;
  out.reserve(ok.size());
  for (Candidate& c : ok) out.push_back(std::move(c.set));
  if (memo) st_.memo.emplace(std::move(key), out);
  return out;
}

bool Interpreter::bind_params(std::string& error) {
  params_.resize(exe_.param_names.size());
  for (std::size_t i = 0; i < exe_.param_names.size(); ++i) {
    if (i < opts_.params.size() && opts_.params[i]) {
      params_[i] = *opts_.params[i];
    } else if (exe_.param_defaults[i]) {
      params_[i] = *exe_.param_defaults[i];
    } else {
      error = fmt::format("start parameter '{}' has no value and no default", exe_.param_names[i]);
      return false;
    }
  }
  return true;
}

ResultSet Interpreter::result_of(std::uint32_t cid, const Frame& f) const {
  const Code& c = exe_.codes[cid];
  ResultSet rs;
  const auto n = static_cast<std::ptrdiff_t>(exe_.symbols[c.lhs].kinds.size());
  rs.lhs.assign(f.slots.begin(), f.slots.begin() + n);
  auto node = std::make_shared<TreeNode>();
  node->symbol = c.lhs;
  node->code = static_cast<int>(cid);
  node->attributes = rs.lhs;
  node->children.assign(f.children.begin() + 1, f.children.end());
  rs.tree = std::move(node);
  return rs;
}

Frame Interpreter::make_frame(const Code& c, const Value* incoming) const {
  Frame f;
  f.slots.resize(c.slot_count);
  for (std::size_t i = 0; i < c.occurrences.size(); ++i) {
    ir::SymbolId s = c.occurrences[i];
    if (s == ir::kNoSymbol) continue;
    const SymbolInfo& info = exe_.symbols[s];
    for (std::size_t k = 0; k < info.initial.size(); ++k)
      f.slots[c.offset[i] + k] = (i == 0 && incoming && info.kinds[k] != ir::AttrKind::Synthesized)
                                     ? incoming[k]
                                     : info.initial[k];
  }
  f.locals.resize(c.local_count);
  f.terminals.resize(c.occurrences.size());
  f.children.resize(c.occurrences.size());
  return f;
}

bool Interpreter::run_code(const Code& c, std::uint32_t cid, Frame& f, std::uint64_t pos, int depth,
                           std::vector<Failure>* failures) {
  struct Choice {
    std::size_t at;
    Frame before;
    std::vector<ResultSet> sets;
    std::size_t next;
  };
  std::vector<Choice> choices;
  step(c.range);
  std::size_t i = 0;
  while (true) {
    if (i == c.top.size()) return true;
    const Instr& in = exe_.instrs[c.top[i]];
    if (in.op == InstrOp::Eval && !exe_.symbols[c.occurrences[in.index]].terminal) {
      step(in.range);
      ir::SymbolId sym = c.occurrences[in.index];
      std::shared_ptr<Explanation> child;
      if (failures) {
        child = std::make_shared<Explanation>();
        child->symbol = sym;
      }
      trace_.emplace_back(in.range, exe_.symbols[sym].name);
      std::vector<ResultSet> sets =
          evaluate(sym, f.slots.data() + c.offset[in.index], child_position(pos, cid, in.index),
                   depth + 1, child.get());
      trace_.pop_back();
      if (sets.empty()) {
        if (failures && failures->size() < 4)
          failures->push_back(
              {cid, in.range, fmt::format("{} is not producible", exe_.symbols[sym].name), child});
      } else {
        if (sets.size() > 1) choices.push_back({i, f, {}, 1});
        apply(c, f, in.index, sets[0]);
        if (sets.size() > 1) choices.back().sets = std::move(sets);
        ++i;
        continue;
      }
    } else {
      if (exec_or_fail(c, cid, in, f, failures)) {
        ++i;
        continue;
      }
    }
    // Backtrack to the most recent Eval point with a result set left.
    while (!choices.empty() && choices.back().next == choices.back().sets.size())
      choices.pop_back();
    if (choices.empty()) return false;
    Choice& ch = choices.back();
    f = ch.before;
    const Instr& at = exe_.instrs[c.top[ch.at]];
    log_event("backtrack", exe_.symbols[c.occurrences[at.index]].name, c, depth, nullptr);
    apply(c, f, at.index, ch.sets[ch.next++]);
    i = ch.at + 1;
  }
}

void Interpreter::apply(const Code& c, Frame& f, std::uint32_t occ, const ResultSet& rs) const {
  const SymbolInfo& info = exe_.symbols[c.occurrences[occ]];
  for (std::size_t k = 0; k < info.kinds.size(); ++k)
    if (info.kinds[k] != ir::AttrKind::Inherited) f.slots[c.offset[occ] + k] = rs.lhs[k];
  f.children[occ] = rs.tree;
}

void Interpreter::step(SourceRange r) {
  if (++st_.steps > st_.limits.max_steps)
    throw EvalError{fmt::format("evaluation step budget of {} exceeded", st_.limits.max_steps), r};
}

bool Interpreter::exec(const Code& c, std::uint32_t cid, const Instr& in, Frame& f,
                       std::vector<Failure>* failures) {
  step(in.range);
  switch (in.op) {
    case InstrOp::Assign: {
      Value v = eval(c, in.value, f);
      *lvalue(c, in.target, f) = std::move(v);
      return true;
    }
    case InstrOp::Let:
      f.locals[in.index] = eval(c, in.value, f);
      return true;
    case InstrOp::Expr:
      eval(c, in.value, f);
      return true;
    case InstrOp::Assert: {
      detail_.clear();
      bool holds = eval(c, in.value, f).truthy();
      if (st_.log) {
        nlohmann::json j{{"event", "assert"},
                         {"production", c.label},
                         {"assert", source_text(opts_.sources, in.range)},
                         {"at", position(in.range)},
                         {"outcome", holds}};
        if (!holds && !detail_.empty()) j["detail"] = detail_;
        *st_.log += j.dump() + "\n";
      }
      if (!holds && failures && failures->size() < 4) {
        std::string text = source_text(opts_.sources, in.range);
        std::string msg = text.empty() ? "assert failed" : fmt::format("`{}` failed", text);
        if (!detail_.empty()) msg += ": " + detail_;
        // Backtracking tries the same assert with other result sets; say each reason once.
        if (std::none_of(failures->begin(), failures->end(),
                         [&](const Failure& fl) { return fl.code == cid && fl.message == msg; }))
          failures->push_back({cid, in.range, std::move(msg), nullptr});
      }
      return holds;
    }
    case InstrOp::For: {
      Value seq = eval(c, in.value, f);
      auto body = [&](Value x) {
        f.locals[in.index] = std::move(x);
        for (std::uint32_t b : in.body)
          if (!exec(c, cid, exe_.instrs[b], f, failures)) return false;
        return true;
      };
      if (seq.kind == Value::Kind::Map) {
        for (const auto& e : seq.map)
          if (!body(Value::make_string(e.first))) return false;
      } else {
        for (Value& e : seq.list)
          if (!body(std::move(e))) return false;
      }
      return true;
    }
    case InstrOp::Eval: {  // terminals: fix the primitive, compute its endpoint
      ir::SymbolId sym = c.occurrences[in.index];
      const SymbolInfo& info = exe_.symbols[sym];
      TerminalState& ts = f.terminals[in.index];
      finish_terminal(info, ts, opts_.promp);
      if (info.endpoint_slot >= 0) {
        if (!info.primitive)
          throw EvalError{fmt::format("the endpoint of terminal '{}' needs a ProMP library "
                                      "(give --library)",
                                      info.name),
                          in.range};
        // An executed primitive passes the count on to the next (runtime/replan.hpp).
        f.slots[c.offset[in.index] + static_cast<std::uint32_t>(info.endpoint_slot)] =
            ts.skipped >= 0 ? Value::make_int(ts.skipped + 1)
                            : Value::make_point(terminal_endpoint(info, ts));
      }
      auto node = std::make_shared<TreeNode>();
      node->symbol = sym;
      node->terminal = ts;
      node->attributes.assign(
          f.slots.begin() + c.offset[in.index],
          f.slots.begin() + c.offset[in.index] + static_cast<std::ptrdiff_t>(info.kinds.size()));
      f.children[in.index] = std::move(node);
      return true;
    }
  }
  return true;
}

bool Interpreter::exec_or_fail(const Code& c, std::uint32_t cid, const Instr& in, Frame& f,
                               std::vector<Failure>* failures) {
  try {
    return exec(c, cid, in, f, failures);
  } catch (const EvalError& e) {
    if (!e.fails_alternative || opts_.strict) throw;
    if (failures && failures->size() < 4)
      failures->push_back({cid, e.range.valid() ? e.range : in.range,
                           e.message + " (the alternative fails; --strict makes it an error)",
                           nullptr});
    return false;
  }
}

Value* Interpreter::lvalue(const Code& c, std::uint32_t id, Frame& f) {
  const Node& n = exe_.nodes[id];
  switch (n.op) {
    case Op::Attr:
      return &f.slots[n.a];
    case Op::Var:
      return &f.locals[n.a];
    case Op::Index: {
      Value* base = lvalue(c, n.args[0], f);
      Value k = eval(c, n.args[1], f);
      if (base->kind == Value::Kind::Map) return &base->at_key(k.text);
      if (base->kind == Value::Kind::List) {
        if (k.integer < 0 || k.integer >= base->size())
          throw EvalError{fmt::format("index {} out of range (size {})", k.integer, base->size()),
                          n.range, true};
        return &base->list[static_cast<std::size_t>(k.integer)];
      }
      break;
    }
    default:
      break;
  }
  throw EvalError{"not an assignable expression", n.range};
}

Value Interpreter::eval(const Code& c, std::uint32_t id, Frame& f) {
  const Node& n = exe_.nodes[id];
  using K = Value::Kind;
  switch (n.op) {
    case Op::Const:
      return n.constant;
    case Op::Attr:
      return f.slots[n.a];
    case Op::Var:
      return f.locals[n.a];
    case Op::Param:
      return params_[n.a];
    case Op::Symbol:
      return Value{};
    case Op::List: {
      Value v = Value::make_list();
      for (std::uint32_t a : n.args) v.list.push_back(eval(c, a, f));
      return v;
    }
    case Op::Map: {
      Value v = Value::make_map();
      for (std::size_t i = 0; i + 1 < n.args.size(); i += 2) {
        Value k = eval(c, n.args[i], f);
        v.at_key(k.text) = eval(c, n.args[i + 1], f);
      }
      return v;
    }
    case Op::Index: {
      Value base = eval(c, n.args[0], f);
      Value k = eval(c, n.args[1], f);
      if (base.kind == K::Map) {
        const Value* e = base.find(k.text);
        if (!e) throw EvalError{fmt::format("no key \"{}\" in the map", k.text), n.range, true};
        return *e;
      }
      if (k.integer < 0 || k.integer >= base.size())
        throw EvalError{fmt::format("index {} out of range (size {})", k.integer, base.size()),
                        n.range, true};
      if (base.kind == K::Point)
        return Value::make_number(base.point[static_cast<Eigen::Index>(k.integer)]);
      if (base.kind == K::String)
        return Value::make_string(base.text.substr(static_cast<std::size_t>(k.integer), 1));
      return base.list[static_cast<std::size_t>(k.integer)];
    }
    case Op::Call:
      return call(c, n, f);
    case Op::Neg: {
      Value v = eval(c, n.args[0], f);
      if (v.kind == K::Int)
        v.integer = checked_int(Op::Neg, 0, v.integer, n.range);
      else if (v.kind == K::Point)
        v.point = -v.point;
      else
        v.number = -v.number;
      return v;
    }
    case Op::Not:
      return Value::make_bool(!eval(c, n.args[0], f).truthy());
    case Op::And:
      return Value::make_bool(eval(c, n.args[0], f).truthy() && eval(c, n.args[1], f).truthy());
    case Op::Or:
      return Value::make_bool(eval(c, n.args[0], f).truthy() || eval(c, n.args[1], f).truthy());
    case Op::Cond:  // only the branch taken is evaluated
      return eval(c, n.args[eval(c, n.args[0], f).truthy() ? 1 : 2], f);
    default:
      break;
  }
  Value a = eval(c, n.args[0], f);
  Value b = eval(c, n.args[1], f);
  return eval_binary(n, std::move(a), std::move(b));
}

Value Interpreter::eval_binary(const Node& n, Value a, Value b) {
  using K = Value::Kind;
  bool ints = a.kind == K::Int && b.kind == K::Int;
  switch (n.op) {
    case Op::Add:
      if (ints) return Value::make_int(checked_int(n.op, a.integer, b.integer, n.range));
      if (a.kind == K::Point) return Value::make_point(a.point + b.point);
      if (a.kind == K::String) return Value::make_string(a.text + b.text);
      if (a.kind == K::List) {
        for (Value& e : b.list) a.list.push_back(std::move(e));
        return a;
      }
      return Value::make_number(a.as_double() + b.as_double());
    case Op::Sub:
      if (ints) return Value::make_int(checked_int(n.op, a.integer, b.integer, n.range));
      if (a.kind == K::Point) return Value::make_point(a.point - b.point);
      return Value::make_number(a.as_double() - b.as_double());
    case Op::Mul:
      if (ints) return Value::make_int(checked_int(n.op, a.integer, b.integer, n.range));
      if (a.kind == K::Point) return Value::make_point(a.point * b.as_double());
      if (b.kind == K::Point) return Value::make_point(b.point * a.as_double());
      return Value::make_number(a.as_double() * b.as_double());
    case Op::Div:
      if (ints && b.integer == 0) throw EvalError{"division by zero", n.range, true};
      if (a.kind == K::Point) return Value::make_point(a.point / b.as_double());
      return Value::make_number(a.as_double() / b.as_double());
    case Op::Mod:
      if (ints) return Value::make_int(checked_int(n.op, a.integer, b.integer, n.range));
      return Value::make_number(std::fmod(a.as_double(), b.as_double()));
    case Op::Eq:
      return Value::make_bool(a == b);
    case Op::Ne:
      return Value::make_bool(!(a == b));
    case Op::Lt:
    case Op::Le:
    case Op::Gt:
    case Op::Ge: {
      int cmp = a.kind == K::String ? a.text.compare(b.text)
                : ints              ? (a.integer < b.integer) ? -1 : (a.integer > b.integer)
                : (a.as_double() < b.as_double()) ? -1
                                                  : (a.as_double() > b.as_double());
      bool r = n.op == Op::Lt   ? cmp < 0
               : n.op == Op::Le ? cmp <= 0
               : n.op == Op::Gt ? cmp > 0
                                : cmp >= 0;
      return Value::make_bool(r);
    }
    case Op::In:
      if (b.kind == K::Map) {
        if (b.find(a.text)) return Value::make_bool(true);
        std::string keys;  // for the explanation, should an assert fail on it
        for (const auto& e : b.map) keys += (keys.empty() ? "keys: '" : ", '") + e.first + "'";
        detail_ =
            fmt::format("'{}' is not a key ({})", a.text, keys.empty() ? "the map is empty" : keys);
        return Value::make_bool(false);
      }
      return Value::make_bool(std::find(b.list.begin(), b.list.end(), a) != b.list.end());
    case Op::NotIn:
      if (b.kind == K::Map) {
        if (!b.find(a.text)) return Value::make_bool(true);
        detail_ = fmt::format("'{}' is a key of the map", a.text);
        return Value::make_bool(false);
      }
      return Value::make_bool(std::find(b.list.begin(), b.list.end(), a) == b.list.end());
    default:
      break;
  }
  throw EvalError{"internal: unknown operation", n.range};
}

Value Interpreter::call(const Code& c, const Node& n, Frame& f) {
  const Builtin& b = exe_.builtins[n.a];
  CallContext ctx{exe_, f, {}, {}, {}, {}, &detail_, &leftover_};
  ctx.code = &c;
  ctx.settings = &opts_.promp;
  std::size_t k = n.args.size();
  ctx.values.resize(k);
  ctx.refs.assign(k, nullptr);
  ctx.occurrence.assign(k, 0);
  for (std::size_t i = 0; i < k; ++i) {
    const Node& a = exe_.nodes[n.args[i]];
    if (i < b.symbolic.size() && b.symbolic[i]) {
      ctx.occurrence[i] = a.a;
    } else if (i < b.inout.size() && b.inout[i]) {
      ctx.refs[i] = lvalue(c, n.args[i], f);
      if (a.op == Op::Index) ctx.label = eval(c, a.args[1], f).text;
    } else {
      ctx.values[i] = eval(c, n.args[i], f);
    }
  }
  try {
    return b.fn(ctx);
  } catch (EvalError& e) {
    if (!e.range.valid()) e.range = n.range;
    throw;
  }
}

std::string Interpreter::position(SourceRange r) const {
  return opts_.sources && r.valid() ? format_position(*opts_.sources, r) : std::string();
}

void Interpreter::log_event(const char* event, const std::string& symbol, const Code& c, int depth,
                            const Frame* f) {
  if (!st_.log) return;
  nlohmann::json j{{"event", event}, {"symbol", symbol}, {"production", c.label}, {"depth", depth}};
  if (f) {
    if (c.lhs != ir::kNoSymbol) {
      nlohmann::json attrs = nlohmann::json::object();
      const auto& ids = exe_.program->symbol_attributes[c.lhs];
      for (std::size_t k = 0; k < ids.size(); ++k)
        attrs[exe_.program->attributes[ids[k]].name] = to_string(f->slots[k], 6);
      j["attributes"] = attrs;
    }
  }
  *st_.log += j.dump() + "\n";
}

std::string cycle_text(const std::vector<std::pair<SourceRange, std::string>>& trace) {
  std::size_t n = trace.size();
  if (n < 2) return {};
  std::size_t period = 0;
  for (std::size_t p = 1; p < n && !period; ++p)
    if (trace[n - 1 - p].first == trace[n - 1].first) period = p;
  if (!period) return {};
  std::size_t repeats = 1;
  while ((repeats + 1) * period <= n) {
    bool same = true;
    for (std::size_t k = 0; k < period && same; ++k)
      same = trace[n - 1 - k].first == trace[n - 1 - k - repeats * period].first;
    if (!same) break;
    ++repeats;
  }
  std::string cycle;
  for (std::size_t k = n - period - 1; k < n; ++k)
    cycle += (cycle.empty() ? "" : " -> ") + trace[k].second;
  return fmt::format(" (the cycle {} repeats {} times)", cycle, repeats);
}

}  // namespace mpg::runtime
