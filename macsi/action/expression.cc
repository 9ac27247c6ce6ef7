#include "macsi/action/expression.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "macsi/common/error.h"

namespace macsi::action {

namespace {

// Recursive-descent parser: expr := term (('+'|'-') term)*; term := unary (('*'|'/') unary)*;
// unary := '-' unary | postfix; postfix := primary ('.' (x|y|z))*;
// primary := number | name | name '(' args ')' | '(' expr ')'.
class Parser {
 public:
  Parser(const std::string& text, const std::string& context, std::vector<Expression::Node>& nodes)
      : s_(text), context_(context), nodes_(nodes) {}

  int ParseAll() {
    const int root = ParseExpr();
    SkipSpace();
    if (pos_ != s_.size()) Error("unexpected '" + std::string(1, s_[pos_]) + "'");
    return root;
  }

 private:
  using Kind = Expression::Node::Kind;

  [[noreturn]] void Error(const std::string& what) const {
    Fail(context_, ": expression '", s_, "': ", what, " at column ", pos_ + 1);
  }
  void SkipSpace() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool Accept(char c) {
    SkipSpace();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  void Expect(char c) {
    if (!Accept(c)) Error(std::string("expected '") + c + "'");
  }
  int Add(Expression::Node n) {
    nodes_.push_back(std::move(n));
    return static_cast<int>(nodes_.size()) - 1;
  }
  int Binary(char op, int a, int b) {
    Expression::Node n;
    n.kind = Kind::kBinary;
    n.op = op;
    n.args = {a, b};
    return Add(n);
  }

  int ParseExpr() {
    int left = ParseTerm();
    for (;;) {
      if (Accept('+')) left = Binary('+', left, ParseTerm());
      else if (Accept('-')) left = Binary('-', left, ParseTerm());
      else return left;
    }
  }
  int ParseTerm() {
    int left = ParseUnary();
    for (;;) {
      if (Accept('*')) left = Binary('*', left, ParseUnary());
      else if (Accept('/')) left = Binary('/', left, ParseUnary());
      else return left;
    }
  }
  int ParseUnary() {
    if (Accept('-')) {
      Expression::Node n;
      n.kind = Kind::kUnaryMinus;
      n.args = {ParseUnary()};
      return Add(n);
    }
    if (Accept('+')) return ParseUnary();
    return ParsePostfix();
  }
  int ParsePostfix() {
    int base = ParsePrimary();
    while (Accept('.')) {
      SkipSpace();
      const std::string c = pos_ < s_.size() ? std::string(1, s_[pos_]) : "";
      if (c != "x" && c != "y" && c != "z") Error("expected a component x, y or z");
      ++pos_;
      if (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_'))
        Error("expected a component x, y or z");
      Expression::Node n;
      n.kind = Kind::kComponent;
      n.name = c;
      n.args = {base};
      base = Add(n);
    }
    return base;
  }
  int ParsePrimary() {
    SkipSpace();
    if (pos_ >= s_.size()) Error("unexpected end");
    const char c = s_[pos_];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      const char* begin = s_.c_str() + pos_;
      char* end = nullptr;
      const double x = std::strtod(begin, &end);
      if (end == begin) Error("malformed number");
      pos_ += static_cast<size_t>(end - begin);
      Expression::Node n;
      n.kind = Kind::kNumber;
      n.number = x;
      return Add(n);
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      const size_t start = pos_;
      while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_')) ++pos_;
      const std::string name = s_.substr(start, pos_ - start);
      if (Accept('(')) {
        Expression::Node n;
        n.kind = Kind::kCall;
        n.name = name;
        if (!Accept(')')) {
          do {
            n.args.push_back(ParseExpr());
          } while (Accept(','));
          Expect(')');
        }
        CheckCall(n);
        return Add(n);
      }
      Expression::Node n;
      n.kind = Kind::kVariable;
      n.name = name;
      return Add(n);
    }
    if (Accept('(')) {
      const int inner = ParseExpr();
      Expect(')');
      return inner;
    }
    Error("unexpected '" + std::string(1, c) + "'");
  }
  void CheckCall(const Expression::Node& n) const {
    static const std::map<std::string, size_t> kArity = {
        {"vec", 3}, {"min", 2},  {"max", 2},  {"clamp", 3}, {"abs", 1},  {"sqrt", 1},
        {"atan2", 2}, {"norm", 1}, {"unit", 1}, {"cos", 1},   {"sin", 1}};
    const auto it = kArity.find(n.name);
    if (it == kArity.end())
      Error("unknown function '" + n.name + "' (functions: vec, min, max, clamp, abs, sqrt, atan2, norm, unit, cos, sin)");
    if (it->second != n.args.size())
      Error("function '" + n.name + "' takes " + std::to_string(it->second) + " arguments, got " +
            std::to_string(n.args.size()));
  }

  const std::string& s_;
  const std::string& context_;
  std::vector<Expression::Node>& nodes_;
  size_t pos_ = 0;
};

}  // namespace

Expression Expression::Parse(const std::string& text, const std::string& context) {
  Expression e;
  e.text_ = text;
  e.context_ = context;
  Parser p(e.text_, e.context_, e.nodes_);
  e.root_ = p.ParseAll();
  return e;
}

Expression Expression::Constant(double x) {
  Expression e;
  e.text_ = std::to_string(x);
  Node n;
  n.number = x;
  e.nodes_.push_back(n);
  e.root_ = 0;
  return e;
}

Value Expression::Evaluate(const Scope& scope) const {
  MACSI_CHECK(root_ >= 0, "evaluating an empty expression");
  return Eval(root_, scope);
}

double Expression::EvaluateNumber(const Scope& scope) const {
  const Value v = Evaluate(scope);
  if (v.is_vector) Fail(context_, ": expression '", text_, "' gives a vector where a number is needed");
  return v.number;
}

Vec3 Expression::EvaluateVector(const Scope& scope) const {
  const Value v = Evaluate(scope);
  if (!v.is_vector) Fail(context_, ": expression '", text_, "' gives a number where a vector is needed");
  return v.vector;
}

std::set<std::string> Expression::Variables() const {
  std::set<std::string> out;
  for (const Node& n : nodes_)
    if (n.kind == Node::Kind::kVariable) out.insert(n.name);
  return out;
}

Value Expression::Eval(int index, const Scope& scope) const {
  const Node& n = nodes_[index];
  auto number = [&](int arg) {
    const Value v = Eval(n.args[arg], scope);
    if (v.is_vector) Fail(context_, ": expression '", text_, "': ", n.name.empty() ? "operator" : n.name, " needs a number");
    return v.number;
  };
  auto vector = [&](int arg) {
    const Value v = Eval(n.args[arg], scope);
    if (!v.is_vector) Fail(context_, ": expression '", text_, "': ", n.name, " needs a vector");
    return v.vector;
  };
  switch (n.kind) {
    case Node::Kind::kNumber:
      return Value::Number(n.number);
    case Node::Kind::kVariable: {
      const auto it = scope.find(n.name);
      if (it == scope.end()) {
        std::string known;
        for (const auto& [k, v] : scope) known += (known.empty() ? "" : ", ") + k;
        Fail(context_, ": expression '", text_, "': unknown variable '", n.name, "' (known: ", known, ")");
      }
      return it->second;
    }
    case Node::Kind::kUnaryMinus: {
      Value v = Eval(n.args[0], scope);
      v.number = -v.number;
      v.vector = -v.vector;
      return v;
    }
    case Node::Kind::kComponent: {
      const Vec3 v = vector(0);
      return Value::Number(n.name == "x" ? v.x() : n.name == "y" ? v.y() : v.z());
    }
    case Node::Kind::kBinary: {
      const Value a = Eval(n.args[0], scope), b = Eval(n.args[1], scope);
      switch (n.op) {
        case '+':
        case '-':
          if (a.is_vector != b.is_vector)
            Fail(context_, ": expression '", text_, "': cannot add or subtract a number and a vector");
          if (a.is_vector) return Value::Vector(n.op == '+' ? Vec3(a.vector + b.vector) : Vec3(a.vector - b.vector));
          return Value::Number(n.op == '+' ? a.number + b.number : a.number - b.number);
        case '*':
          if (a.is_vector && b.is_vector) Fail(context_, ": expression '", text_, "': cannot multiply two vectors");
          if (a.is_vector) return Value::Vector(a.vector * b.number);
          if (b.is_vector) return Value::Vector(a.number * b.vector);
          return Value::Number(a.number * b.number);
        case '/':
          if (b.is_vector) Fail(context_, ": expression '", text_, "': cannot divide by a vector");
          if (b.number == 0) Fail(context_, ": expression '", text_, "': division by zero");
          if (a.is_vector) return Value::Vector(a.vector / b.number);
          return Value::Number(a.number / b.number);
        default:
          MACSI_CHECK(false, "unknown operator");
      }
      return Value::Number(0);
    }
    case Node::Kind::kCall: {
      const std::string& f = n.name;
      if (f == "vec") return Value::Vector(Vec3(number(0), number(1), number(2)));
      if (f == "min") return Value::Number(std::min(number(0), number(1)));
      if (f == "max") return Value::Number(std::max(number(0), number(1)));
      if (f == "clamp") {
        const double x = number(0), lo = number(1), hi = number(2);
        return Value::Number(std::min(std::max(x, lo), hi));
      }
      if (f == "abs") return Value::Number(std::fabs(number(0)));
      if (f == "sqrt") return Value::Number(std::sqrt(std::max(0.0, number(0))));
      if (f == "atan2") return Value::Number(std::atan2(number(0), number(1)));
      if (f == "cos") return Value::Number(std::cos(number(0)));
      if (f == "sin") return Value::Number(std::sin(number(0)));
      if (f == "norm") return Value::Number(vector(0).norm());
      if (f == "unit") {
        const Vec3 v = vector(0);
        if (v.norm() < 1e-12) Fail(context_, ": expression '", text_, "': unit() of a zero vector");
        return Value::Vector(v.normalized());
      }
      MACSI_CHECK(false, "unknown function ", f);
    }
  }
  MACSI_CHECK(false, "unknown expression node");
}

}  // namespace macsi::action
