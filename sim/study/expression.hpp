#pragma once
/// The one expression language of the files that judge runs: `tune`'s objective and constraints
/// (`mean(rms_Lh_e_m) + 2 * std(rms_Lh_e_m)`, `max(max_Lh_e_m) <= 1`) and `compare`'s checks
/// (`stsmc.tv_w_cmd_radps_per_s <= 0.5 * smc.tv_w_cmd_radps_per_s`, `p95(stsmc.max_Lh_e_m) <=
/// 0.9`).
///
/// An expression is numbers and atoms joined by + - * /, with unary signs and parentheses; an
/// atom is a name (letters, digits, `_` and `.`), bare or as `function(name)`. A comparison is two
/// expressions and one of <=, <, >=, >, ==. Which atoms a file may use is its own: the caller's
/// language checks each atom as it is read, so a wrong one is reported where it stands.

#include <compare>
#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace twistbench {

/// A named value an expression reads: `name`, or `function(name)`.
struct Atom {
  std::string function;  ///< "" for a bare name
  std::string name;
  auto operator<=>(const Atom&) const = default;
  /// As written: `mean(rms_Lh_e_m)`, `stsmc.rms_Lh_e_m`.
  std::string Text() const;
};

/// Why an atom is not one of the language's, and whether the fault is in its name (else at the
/// atom's start).
struct AtomProblem {
  std::string why;
  bool at_name = false;
};

/// What a file's expressions may hold.
struct ExpressionLanguage {
  /// What a term may be, for "expected ...": "a number or controller.metric".
  std::string_view term;
  /// nullopt for an atom the language has, else why not.
  std::function<std::optional<AtomProblem>(const Atom&)> check;
};

/// An expression's bounds (docs/limits.md): parentheses and signs nested at most this deep,
/// and at most this many terms and operators, so neither parsing nor evaluating recurses far.
inline constexpr int kMaxExpressionDepth = 64;
inline constexpr std::size_t kMaxExpressionTerms = 1000;

class Expression {
 public:
  /// Parses `text` as one expression; on failure nullopt with `why` and the 0-based offset of the
  /// problem in `text`.
  static std::optional<Expression> Parse(std::string_view text, const ExpressionLanguage& language,
                                         std::string& why, std::size_t& offset);
  /// Its value, each atom's from `value` (NaN propagates: an atom without a value gives NaN).
  double Evaluate(const std::function<double(const Atom&)>& value) const;
  /// Its value for these atoms' values (NaN for an atom not among them).
  double Evaluate(const std::map<Atom, double>& values) const;
  /// The atoms it reads, each once, in order of appearance.
  const std::vector<Atom>& atoms() const { return atoms_; }
  /// True when it is a lone atom (`p95(stsmc.max_Lh_e_m)`).
  bool IsAtom() const;
  /// The text it was parsed from.
  const std::string& text() const { return text_; }

 private:
  struct Node {
    char op = 0;         ///< '+', '-', '*', '/', 'n' (negate), 'c' (constant), 'a' (atom)
    double value = 0.0;  ///< 'c'
    int atom = -1;       ///< 'a': index into atoms_
    int left = -1, right = -1;
  };
  double Eval(int node, const std::vector<double>& values) const;
  std::vector<Node> nodes_;
  std::vector<Atom> atoms_;
  int root_ = -1;
  std::string text_;
  friend class ExpressionParser;
};

enum class Comparator { kLessEqual, kLess, kGreaterEqual, kGreater, kEqual };

/// "<=", "<", ">=", ">", "==".
std::string_view ComparatorText(Comparator op);
/// Whether `a op b` holds (false when either is NaN).
bool Holds(Comparator op, double a, double b);
/// True for < and <=: the comparison holds below its bound.
bool IsBelow(Comparator op);

/// `lhs op rhs`.
struct Comparison {
  std::string text;
  Expression lhs, rhs;
  Comparator op = Comparator::kLessEqual;
};

/// Parses one comparison whose operator is one of `allowed`; on failure nullopt with `why` and
/// the offset of the problem.
std::optional<Comparison> ParseComparison(std::string_view text, const ExpressionLanguage& language,
                                          std::span<const Comparator> allowed, std::string& why,
                                          std::size_t& offset);

/// Every comparator, and those without == (a bound or an interval never equals).
std::span<const Comparator> AllComparators();
std::span<const Comparator> InequalityComparators();

}  // namespace twistbench
