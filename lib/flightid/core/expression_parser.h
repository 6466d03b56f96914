// The one parser of expressions (the grammar is in flightid/core/expression.h),
// a template over what a parse builds. TapeBuilder::Compile emits tape
// instructions through it, ReferencedNames collects the names, and the
// dimensional analysis of model files (flightid/models/unit_check.h) infers
// units with it.
//
// The parser owns the syntax, the built-in functions, the look-up of tables
// and the checks of calls (unknown function, number of arguments); each error
// is an InputError at its column. The backend gives each node its meaning, in
// the order a left-to-right, bottom-up reading meets the nodes (the order in
// which the tape compiler emits instructions). A Backend has
//   using Value = ...;  // what a sub-expression stands for
//   Value Number(double value, TextSpan span);
//   Value Name(const std::string& name, TextSpan span);
//   Value Group(const Value& inner, TextSpan span);       // '(' inner ')'
//   Value Unary(OpCode op, const Value& x, TextSpan span);  // kNeg, and the
//                                                           // 1-argument
//                                                           functions
//   Value Binary(OpCode op, const Value& a, const Value& b, TextSpan span);
//                                  // + - * /, and atan2 min max
//   Value Power(const Value& base, const Value& exponent, TextSpan span);
//   Value Table(int index, const std::vector<Value>& args, TextSpan span);
//   Value Inline(int index, const std::vector<Value>& args, TextSpan span);
// where `span` is the node's text (without surrounding spaces) and `index`
// the called table's (inline function's) place in the list given to the
// parser. Without a table list (names only), calls are neither checked nor
// given to the backend: their value is Value{}. A backend that expands an
// inline function parses its body with ArgumentBinding (below).
#pragma once

#include <cctype>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "flightid/core/error.h"
#include "flightid/core/expression.h"
#include "flightid/core/names.h"

namespace flightid {

// Characters [begin, end) of the expression text.
struct TextSpan {
  size_t begin = 0;
  size_t end = 0;
};

struct FunctionInfo {
  OpCode op;
  int arity;
};

// sin cos tan asin acos atan atan2 sqrt exp log abs min max.
const std::map<std::string, FunctionInfo>& ExpressionFunctions();

// The value of `op` on constants, as the tape compiler folds it (b is unused
// by the one-argument operations).
double FoldConstant(OpCode op, double a, double b);

// Throws InputError at character `at` of the expression that starts at
// `where`.
[[noreturn]] void FailAt(const SourceLocation& where,
                         size_t at,
                         const std::string& message);

template <typename Backend>
class ExpressionParser {
 public:
  using Value = typename Backend::Value;

  ExpressionParser(const std::string& text,
                   const SourceLocation& where,
                   Backend* backend,
                   const std::vector<LookupTable>* tables,
                   const std::vector<InlineFunction>* functions = nullptr)
      : text_(text),
        where_(where),
        backend_(backend),
        tables_(tables),
        functions_(functions) {}

  Value Parse() {
    SkipSpace();
    if (pos_ >= text_.size()) Fail(pos_, "empty expression");
    Value result = Expression();
    SkipSpace();
    if (pos_ < text_.size()) {
      Fail(pos_, "unexpected '" + std::string(1, text_[pos_]) +
                     "' (expected an operator or the end)");
    }
    return result;
  }

 private:
  Value Expression() {
    const size_t begin = NextNonSpace();
    Value left = Term();
    for (;;) {
      SkipSpace();
      if (pos_ >= text_.size() || (text_[pos_] != '+' && text_[pos_] != '-'))
        return left;
      const OpCode op = text_[pos_++] == '+' ? OpCode::kAdd : OpCode::kSub;
      const Value right = Term();
      left = backend_->Binary(op, left, right, Span(begin));
    }
  }

  Value Term() {
    const size_t begin = NextNonSpace();
    Value left = Unary();
    for (;;) {
      SkipSpace();
      if (pos_ >= text_.size() || (text_[pos_] != '*' && text_[pos_] != '/'))
        return left;
      const OpCode op = text_[pos_++] == '*' ? OpCode::kMul : OpCode::kDiv;
      const Value right = Unary();
      left = backend_->Binary(op, left, right, Span(begin));
    }
  }

  // Nesting deeper than this is refused, not recursed into: a hand-typed model
  // never needs it, and a hostile file must not exhaust the stack.
  static constexpr int kMaxDepth = 200;
  struct DepthGuard {
    DepthGuard(ExpressionParser* p, size_t at) : parser(p) {
      if (++parser->depth_ > kMaxDepth) {
        parser->Fail(at, "expression nested more than " +
                             std::to_string(kMaxDepth) + " levels deep");
      }
    }
    ~DepthGuard() { --parser->depth_; }
    ExpressionParser* parser;
  };

  Value Unary() {
    const DepthGuard guard(this, pos_);
    SkipSpace();
    if (pos_ < text_.size() && (text_[pos_] == '-' || text_[pos_] == '+')) {
      const size_t begin = pos_;
      const bool negate = text_[pos_++] == '-';
      const Value x = Unary();
      return negate ? backend_->Unary(OpCode::kNeg, x, Span(begin)) : x;
    }
    return Power();
  }

  Value Power() {
    const size_t begin = pos_;
    const Value base = Primary();
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == '^') {
      ++pos_;
      const Value exponent = Unary();
      return backend_->Power(base, exponent, Span(begin));
    }
    return base;
  }

  Value Primary() {
    SkipSpace();
    if (pos_ >= text_.size())
      Fail(pos_, "expected a number, a name or '(' at the end");
    const char c = text_[pos_];
    if (c == '(') {
      const size_t open = pos_++;
      const Value inner = Expression();
      SkipSpace();
      if (pos_ >= text_.size() || text_[pos_] != ')')
        Fail(open, "unbalanced '(': no matching ')'");
      ++pos_;
      return backend_->Group(inner, TextSpan{open, pos_});
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.')
      return Number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_')
      return NameOrCall();
    Fail(pos_, "unexpected '" + std::string(1, c) +
                   "' (expected a number, a name or '(')");
  }

  Value Number() {
    const size_t start = pos_;
    while (pos_ < text_.size() &&
           (std::isdigit(static_cast<unsigned char>(text_[pos_])) ||
            text_[pos_] == '.'))
      ++pos_;
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      size_t p = pos_ + 1;
      if (p < text_.size() && (text_[p] == '+' || text_[p] == '-')) ++p;
      if (p < text_.size() &&
          std::isdigit(static_cast<unsigned char>(text_[p]))) {
        pos_ = p;
        while (pos_ < text_.size() &&
               std::isdigit(static_cast<unsigned char>(text_[pos_])))
          ++pos_;
      }
    }
    const std::string token = text_.substr(start, pos_ - start);
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size())
      Fail(start, "malformed number '" + token + "'");
    return backend_->Number(v, TextSpan{start, pos_});
  }

  Value NameOrCall() {
    const size_t start = pos_;
    while (pos_ < text_.size() &&
           (std::isalnum(static_cast<unsigned char>(text_[pos_])) ||
            text_[pos_] == '_')) {
      ++pos_;
    }
    const std::string name = text_.substr(start, pos_ - start);
    const size_t name_end = pos_;
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == '(') {
      const auto f = ExpressionFunctions().find(name);
      int table = -1, inline_function = -1;
      if (f == ExpressionFunctions().end() && tables_) {
        for (size_t t = 0; t < tables_->size(); ++t) {
          if ((*tables_)[t].name == name) table = static_cast<int>(t);
        }
        for (size_t i = 0; table < 0 && functions_ && i < functions_->size();
             ++i) {
          if ((*functions_)[i].name == name)
            inline_function = static_cast<int>(i);
        }
        if (table < 0 && inline_function < 0) {
          std::vector<std::string> fn;
          for (const auto& [n, info] : ExpressionFunctions()) fn.push_back(n);
          for (const auto& t : *tables_) fn.push_back(t.name);
          if (functions_) {
            for (const auto& g : *functions_) fn.push_back(g.name);
          }
          Fail(start, "unknown function '" + name + "'" + DidYouMean(name, fn));
        }
      }
      ++pos_;
      std::vector<Value> args;
      SkipSpace();
      if (pos_ < text_.size() && text_[pos_] == ')') {
        ++pos_;
      } else {
        for (;;) {
          args.push_back(Expression());
          SkipSpace();
          if (pos_ < text_.size() && text_[pos_] == ',') {
            ++pos_;
            continue;
          }
          if (pos_ < text_.size() && text_[pos_] == ')') {
            ++pos_;
            break;
          }
          Fail(pos_, "expected ',' or ')' in the arguments of " + name);
        }
      }
      // Names only (ReferencedNames): any function; the compiler checks it.
      if (!tables_) return Value{};
      const TextSpan span{start, pos_};
      if (table >= 0) {
        const LookupTable& t = (*tables_)[static_cast<size_t>(table)];
        if (static_cast<int>(args.size()) != t.arity()) {
          Fail(start, "table " + t.name + " is " + std::to_string(t.arity()) +
                          "-D: it takes " + std::to_string(t.arity()) +
                          " argument" + (t.arity() == 1 ? "" : "s") + ", got " +
                          std::to_string(args.size()));
        }
        return backend_->Table(table, args, span);
      }
      if (inline_function >= 0) {
        const InlineFunction& g =
            (*functions_)[static_cast<size_t>(inline_function)];
        if (args.size() != g.parameters.size()) {
          Fail(start, name + " takes " + std::to_string(g.parameters.size()) +
                          " argument" + (g.parameters.size() == 1 ? "" : "s") +
                          " (" + Join(g.parameters) + "), got " +
                          std::to_string(args.size()));
        }
        return backend_->Inline(inline_function, args, span);
      }
      if (static_cast<int>(args.size()) != f->second.arity) {
        Fail(start, name + " takes " + std::to_string(f->second.arity) +
                        " argument" + (f->second.arity == 1 ? "" : "s") +
                        ", got " + std::to_string(args.size()));
      }
      return args.size() == 1
                 ? backend_->Unary(f->second.op, args[0], span)
                 : backend_->Binary(f->second.op, args[0], args[1], span);
    }
    return backend_->Name(name, TextSpan{start, name_end});
  }

  // The first non-space character from the current position (which stays).
  size_t NextNonSpace() const {
    size_t p = pos_;
    while (p < text_.size() &&
           std::isspace(static_cast<unsigned char>(text_[p])))
      ++p;
    return p;
  }

  // From `begin` to the current position, without trailing spaces.
  TextSpan Span(size_t begin) const {
    size_t end = pos_;
    while (end > begin &&
           std::isspace(static_cast<unsigned char>(text_[end - 1])))
      --end;
    return TextSpan{begin, end};
  }

  void SkipSpace() {
    while (pos_ < text_.size() &&
           std::isspace(static_cast<unsigned char>(text_[pos_])))
      ++pos_;
  }

  [[noreturn]] void Fail(size_t at, const std::string& message) const {
    FailAt(where_, at, message);
  }

  static std::string Join(const std::vector<std::string>& names) {
    std::string s;
    for (size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
    return s;
  }

  const std::string& text_;
  const SourceLocation& where_;
  Backend* backend_;
  const std::vector<LookupTable>* tables_;
  const std::vector<InlineFunction>* functions_;
  size_t pos_ = 0;
  int depth_ = 0;
};

// The body of an inline function parsed for `Backend` with the call's
// argument values in place of the parameter names; every node takes the
// call's span, so what the backend reports points at the call. A body refers
// to its parameters and numbers only (and to the math functions).
template <typename Backend>
class ArgumentBinding {
 public:
  using Value = typename Backend::Value;

  ArgumentBinding(Backend* inner,
                  const InlineFunction& function,
                  const std::vector<Value>& args,
                  TextSpan call)
      : inner_(inner), function_(function), args_(args), call_(call) {}

  // The value of the call: its body parsed with the arguments bound.
  static Value Expand(Backend* inner,
                      const InlineFunction& function,
                      const std::vector<Value>& args,
                      TextSpan call) {
    static const std::vector<LookupTable> kNoTables;
    ArgumentBinding binding(inner, function, args, call);
    const SourceLocation where{"built-in function " + function.name, 0, 0};
    return ExpressionParser<ArgumentBinding>(function.body, where, &binding,
                                             &kNoTables)
        .Parse();
  }

  Value Number(double value, TextSpan) { return inner_->Number(value, call_); }
  Value Name(const std::string& name, TextSpan) {
    for (size_t i = 0; i < function_.parameters.size(); ++i) {
      if (function_.parameters[i] == name) return args_[i];
    }
    FLIGHTID_CHECK(false &&
                   "an inline function's body names only its "
                   "parameters");
    return Value{};
  }
  Value Group(const Value& inner, TextSpan) {
    return inner_->Group(inner, call_);
  }
  Value Unary(OpCode op, const Value& x, TextSpan) {
    return inner_->Unary(op, x, call_);
  }
  Value Binary(OpCode op, const Value& a, const Value& b, TextSpan) {
    return inner_->Binary(op, a, b, call_);
  }
  Value Power(const Value& base, const Value& exponent, TextSpan) {
    return inner_->Power(base, exponent, call_);
  }
  Value Table(int, const std::vector<Value>&, TextSpan) {
    FLIGHTID_CHECK(false && "an inline function's body calls no table");
    return Value{};
  }
  Value Inline(int, const std::vector<Value>&, TextSpan) {
    FLIGHTID_CHECK(false && "an inline function's body calls no function");
    return Value{};
  }

 private:
  Backend* inner_;
  const InlineFunction& function_;
  const std::vector<Value>& args_;
  TextSpan call_;
};

}  // namespace flightid
