#include "sim/study/expression.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace twistbench {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr Comparator kAll[] = {Comparator::kLessEqual, Comparator::kLess, Comparator::kGreaterEqual,
                               Comparator::kGreater, Comparator::kEqual};

bool IsNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '.';
}

}  // namespace

std::string Atom::Text() const { return function.empty() ? name : function + "(" + name + ")"; }

// A recursive-descent reader over one text: sums of products of signed primaries.
class ExpressionParser {
 public:
  ExpressionParser(std::string_view text, const ExpressionLanguage& language)
      : text_(text), language_(language) {}

  /// One expression from the current position into `out`; false on a problem (why_, fail_at_).
  bool Read(Expression& out) {
    out_ = &out;
    Skip();
    const std::size_t start = pos_;
    const int root = Sum();
    if (root < 0) return false;
    out.root_ = root;
    std::size_t end = pos_;
    while (end > start && std::isspace(static_cast<unsigned char>(text_[end - 1]))) --end;
    out.text_ = std::string(text_.substr(start, end - start));
    return true;
  }
  /// The comparator at the current position, consumed; nullopt (and nothing consumed) if none.
  std::optional<Comparator> ReadComparator() {
    Skip();
    // longest first, so that <= is not read as <
    for (const Comparator op : {Comparator::kLessEqual, Comparator::kGreaterEqual,
                                Comparator::kEqual, Comparator::kLess, Comparator::kGreater}) {
      const std::string_view t = ComparatorText(op);
      if (text_.substr(pos_, t.size()) == t) {
        pos_ += t.size();
        return op;
      }
    }
    return std::nullopt;
  }
  bool AtEnd() {
    Skip();
    return pos_ >= text_.size();
  }
  bool AtComparatorChar() {
    Skip();
    return pos_ < text_.size() && (text_[pos_] == '<' || text_[pos_] == '>' || text_[pos_] == '=');
  }
  void Fail(std::string why) { Fail(std::move(why), pos_); }
  void Fail(std::string why, std::size_t at) {
    if (why_.empty()) {
      why_ = std::move(why);
      fail_at_ = at;
    }
  }
  std::size_t pos() const { return pos_; }
  const std::string& why() const { return why_; }
  std::size_t fail_at() const { return fail_at_; }

 private:
  void Skip() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  int Add(Expression::Node n) {
    if (out_->nodes_.size() >= kMaxExpressionTerms) {
      return Failed(fmt::format("more than {} terms and operators", kMaxExpressionTerms));
    }
    out_->nodes_.push_back(n);
    return static_cast<int>(out_->nodes_.size()) - 1;
  }
  // one level deeper (a parenthesis, a sign), refused past kMaxExpressionDepth: the parser and
  // the evaluator recurse once a level
  bool Deeper() {
    if (++depth_ <= kMaxExpressionDepth) return true;
    Fail(fmt::format("nested more than {} deep", kMaxExpressionDepth));
    return false;
  }
  int Failed(std::string why) {
    Fail(std::move(why));
    return -1;
  }
  int Sum() {
    int left = Product();
    while (left >= 0) {
      Skip();
      if (pos_ >= text_.size() || (text_[pos_] != '+' && text_[pos_] != '-')) break;
      const char op = text_[pos_++];
      const int right = Product();
      if (right < 0) return -1;
      left = Add({op, 0.0, -1, left, right});
    }
    return left;
  }
  int Product() {
    int left = Unary();
    while (left >= 0) {
      Skip();
      if (pos_ >= text_.size() || (text_[pos_] != '*' && text_[pos_] != '/')) break;
      const char op = text_[pos_++];
      const int right = Unary();
      if (right < 0) return -1;
      left = Add({op, 0.0, -1, left, right});
    }
    return left;
  }
  int Unary() {
    Skip();
    if (pos_ < text_.size() && (text_[pos_] == '-' || text_[pos_] == '+')) {
      const bool negate = text_[pos_++] == '-';
      if (!Deeper()) return -1;
      const int inner = Unary();
      --depth_;
      if (inner < 0 || !negate) return inner;
      return Add({'n', 0.0, -1, inner, -1});
    }
    return Primary();
  }
  std::string_view Name() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && IsNameChar(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }
  int Primary() {
    Skip();
    if (pos_ >= text_.size()) return Failed(fmt::format("expected {}", language_.term));
    const char c = text_[pos_];
    if (c == '(') {
      ++pos_;
      if (!Deeper()) return -1;
      const int inner = Sum();
      --depth_;
      if (inner < 0) return -1;
      Skip();
      if (pos_ >= text_.size() || text_[pos_] != ')') return Failed("expected )");
      ++pos_;
      return inner;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      double value = 0.0;
      const auto [end, ec] =
          std::from_chars(text_.data() + pos_, text_.data() + text_.size(), value);
      if (ec != std::errc() || !std::isfinite(value)) return Failed("not a finite number");
      pos_ = static_cast<std::size_t>(end - text_.data());
      return Add({'c', value, -1, -1, -1});
    }
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return AtomAt();
    return Failed(fmt::format("expected {} (got '{}')", language_.term, c));
  }
  int AtomAt() {
    const std::size_t start = pos_;
    Atom atom;
    std::size_t name_at = start;
    atom.name = std::string(Name());
    const std::size_t after_word = pos_;
    Skip();
    if (pos_ < text_.size() && text_[pos_] == '(') {
      ++pos_;
      Skip();
      atom.function = std::move(atom.name);
      name_at = pos_;
      atom.name = std::string(Name());
      if (atom.name.empty())
        return Failed(fmt::format("expected a name inside {}(", atom.function));
      Skip();
      if (pos_ >= text_.size() || text_[pos_] != ')') return Failed("expected )");
      ++pos_;
    } else {
      pos_ = after_word;
    }
    if (language_.check) {
      if (const auto problem = language_.check(atom)) {
        Fail(problem->why, problem->at_name ? name_at : start);
        return -1;
      }
    }
    auto& list = out_->atoms_;
    auto found = std::find(list.begin(), list.end(), atom);
    if (found == list.end()) {
      list.push_back(std::move(atom));
      found = list.end() - 1;
    }
    return Add({'a', 0.0, static_cast<int>(found - list.begin()), -1, -1});
  }

  std::string_view text_;
  const ExpressionLanguage& language_;
  Expression* out_ = nullptr;
  std::size_t pos_ = 0;
  int depth_ = 0;
  std::string why_;
  std::size_t fail_at_ = 0;
};

std::optional<Expression> Expression::Parse(std::string_view text,
                                            const ExpressionLanguage& language, std::string& why,
                                            std::size_t& offset) {
  Expression e;
  ExpressionParser parser(text, language);
  if (parser.Read(e) && !parser.AtEnd()) parser.Fail("unexpected text after the expression");
  if (!parser.why().empty()) {
    why = parser.why();
    offset = parser.fail_at();
    return std::nullopt;
  }
  return e;
}

double Expression::Eval(int node, const std::vector<double>& values) const {
  const Node& n = nodes_[static_cast<std::size_t>(node)];
  switch (n.op) {
    case 'c':
      return n.value;
    case 'a':
      return values[static_cast<std::size_t>(n.atom)];
    case 'n':
      return -Eval(n.left, values);
    case '+':
      return Eval(n.left, values) + Eval(n.right, values);
    case '-':
      return Eval(n.left, values) - Eval(n.right, values);
    case '*':
      return Eval(n.left, values) * Eval(n.right, values);
    case '/':
      return Eval(n.left, values) / Eval(n.right, values);
  }
  return kNaN;
}

double Expression::Evaluate(const std::function<double(const Atom&)>& value) const {
  if (root_ < 0) return kNaN;
  std::vector<double> v;
  v.reserve(atoms_.size());
  for (const Atom& a : atoms_) v.push_back(value(a));
  return Eval(root_, v);
}

double Expression::Evaluate(const std::map<Atom, double>& values) const {
  return Evaluate([&](const Atom& a) {
    const auto found = values.find(a);
    return found == values.end() ? kNaN : found->second;
  });
}

bool Expression::IsAtom() const {
  return root_ >= 0 && nodes_[static_cast<std::size_t>(root_)].op == 'a';
}

std::string_view ComparatorText(Comparator op) {
  switch (op) {
    case Comparator::kLessEqual:
      return "<=";
    case Comparator::kLess:
      return "<";
    case Comparator::kGreaterEqual:
      return ">=";
    case Comparator::kGreater:
      return ">";
    case Comparator::kEqual:
      return "==";
  }
  return "?";
}

bool Holds(Comparator op, double a, double b) {
  switch (op) {
    case Comparator::kLessEqual:
      return a <= b;
    case Comparator::kLess:
      return a < b;
    case Comparator::kGreaterEqual:
      return a >= b;
    case Comparator::kGreater:
      return a > b;
    case Comparator::kEqual:
      return a == b;
  }
  return false;
}

bool IsBelow(Comparator op) { return op == Comparator::kLess || op == Comparator::kLessEqual; }

std::span<const Comparator> AllComparators() { return kAll; }
std::span<const Comparator> InequalityComparators() { return std::span(kAll).first(4); }

std::optional<Comparison> ParseComparison(std::string_view text, const ExpressionLanguage& language,
                                          std::span<const Comparator> allowed, std::string& why,
                                          std::size_t& offset) {
  Comparison c;
  c.text = std::string(text);
  ExpressionParser parser(text, language);
  std::vector<std::string_view> names;
  for (const Comparator op : allowed) names.push_back(ComparatorText(op));
  const auto expected = [&] {
    parser.Fail(fmt::format("expected a comparison: one of {}", fmt::join(names, ", ")));
  };
  if (parser.Read(c.lhs)) {
    const std::size_t op_at = parser.pos();
    const auto op = parser.ReadComparator();
    if (!op) {
      expected();
    } else if (std::find(allowed.begin(), allowed.end(), *op) == allowed.end()) {
      parser.Fail(
          fmt::format("{} is not one of {} here", ComparatorText(*op), fmt::join(names, ", ")),
          text.find_first_not_of(" \t", op_at));
    } else if (c.op = *op; parser.Read(c.rhs)) {
      if (parser.AtComparatorChar()) {
        parser.Fail("a second comparison: a check is one expression, an operator and another");
      } else if (!parser.AtEnd()) {
        parser.Fail("unexpected text after the comparison");
      }
    }
  }
  if (!parser.why().empty()) {
    why = parser.why();
    offset = parser.fail_at();
    return std::nullopt;
  }
  return c;
}

}  // namespace twistbench
