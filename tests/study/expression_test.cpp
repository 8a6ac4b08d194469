// The one expression language of tune's objectives and compare's checks: its grammar, its
// arithmetic, and the languages' own atoms, each refused where it stands.
#include "sim/study/expression.hpp"

#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "sim/study/compare.hpp"
#include "sim/study/tune.hpp"

namespace twistbench {
namespace {

// a language that takes any atom
const ExpressionLanguage kAny{.term = "a number or a name", .check = nullptr};

Expression Parse(const std::string& text) {
  std::string why;
  std::size_t offset = 0;
  auto e = Expression::Parse(text, kAny, why, offset);
  EXPECT_TRUE(e.has_value()) << text << ": " << why << " at " << offset;
  return e.value_or(Expression{});
}

TEST(ExpressionTest, ArithmeticHasPrecedenceSignsAndParentheses) {
  const std::map<Atom, double> v = {{{"", "a.x"}, 2.0}, {{"f", "y"}, 3.0}};
  EXPECT_DOUBLE_EQ(Parse("1 + 2 * 3").Evaluate(v), 7.0);
  EXPECT_DOUBLE_EQ(Parse("(1 + 2) * 3").Evaluate(v), 9.0);
  EXPECT_DOUBLE_EQ(Parse("8 / 4 / 2").Evaluate(v), 1.0);  // left to right
  EXPECT_DOUBLE_EQ(Parse("1 - 2 - 3").Evaluate(v), -4.0);
  EXPECT_DOUBLE_EQ(Parse("- -a.x + +1").Evaluate(v), 3.0);
  EXPECT_DOUBLE_EQ(Parse("a.x * f(y) - 1e-1").Evaluate(v), 5.9);
  EXPECT_DOUBLE_EQ(Parse("f (y)").Evaluate(v), 3.0);        // a space before the parenthesis
  EXPECT_TRUE(std::isnan(Parse("a.x + b.x").Evaluate(v)));  // a value it lacks
  const Expression e = Parse("a.x * a.x + f(y)");
  ASSERT_EQ(e.atoms().size(), 2u);  // each atom once
  EXPECT_EQ(e.atoms()[1].Text(), "f(y)");
  EXPECT_TRUE(Parse(" f(y) ").IsAtom());
  EXPECT_FALSE(Parse("f(y) * 1").IsAtom());
}

// nesting and size are bounded, so a hostile objective (20,000 parentheses, a 1 MB sum) is
// refused where it goes too deep or too long instead of overflowing the stack
TEST(ExpressionTest, DepthAndSizeAreBounded) {
  const auto refusal = [](const std::string& text) {
    std::string why;
    std::size_t offset = 0;
    const auto e = Expression::Parse(text, kAny, why, offset);
    return e ? std::string("parsed") : why + " at " + std::to_string(offset);
  };
  const auto nested = [](int depth, const std::string& open, const std::string& close) {
    std::string text;
    for (int i = 0; i < depth; ++i) text += open;
    text += "1";
    for (int i = 0; i < depth; ++i) text += close;
    return text;
  };
  EXPECT_DOUBLE_EQ(Parse(nested(kMaxExpressionDepth, "(", ")")).Evaluate(std::map<Atom, double>{}),
                   1.0);
  EXPECT_EQ(refusal(nested(kMaxExpressionDepth + 1, "(", ")")), "nested more than 64 deep at 65");
  EXPECT_EQ(refusal(nested(20000, "(", ")")), "nested more than 64 deep at 65");
  EXPECT_EQ(refusal(nested(20000, "-", "")), "nested more than 64 deep at 65");
  std::string sum = "1";
  for (int i = 1; i < 500; ++i) sum += "+1";  // 999 nodes
  EXPECT_DOUBLE_EQ(Parse(sum).Evaluate(std::map<Atom, double>{}), 500.0);
  for (int i = 0; i < 500000; ++i) sum += "+1";
  EXPECT_EQ(refusal(sum), "more than 1000 terms and operators at 1001");
}

TEST(ExpressionTest, ComparisonsReadOneOperatorOfTheAllowed) {
  std::string why;
  std::size_t at = 0;
  const auto c = ParseComparison("a.x + 1 >= 2 * a.x", kAny, AllComparators(), why, at);
  ASSERT_TRUE(c.has_value()) << why;
  EXPECT_EQ(c->op, Comparator::kGreaterEqual);
  EXPECT_EQ(c->lhs.text(), "a.x + 1");
  EXPECT_EQ(c->rhs.text(), "2 * a.x");
  EXPECT_TRUE(
      Holds(c->op, c->lhs.Evaluate({{{"", "a.x"}, 1.0}}), c->rhs.Evaluate({{{"", "a.x"}, 1.0}})));
  EXPECT_FALSE(Holds(Comparator::kLess, NAN, 1.0));
  EXPECT_FALSE(ParseComparison("a.x == 1", kAny, InequalityComparators(), why, at));
  EXPECT_EQ(why, "== is not one of <=, <, >=, > here");
  EXPECT_EQ(at, 4u);
  EXPECT_FALSE(ParseComparison("1 < a.x < 2", kAny, AllComparators(), why, at));
  EXPECT_NE(why.find("a second comparison"), std::string::npos) << why;
  EXPECT_EQ(at, 8u);
  EXPECT_FALSE(ParseComparison("a.x <= (1", kAny, AllComparators(), why, at));
  EXPECT_EQ(why, "expected )");
  EXPECT_EQ(at, 9u);
  EXPECT_FALSE(ParseComparison("a.x <= $", kAny, AllComparators(), why, at));
  EXPECT_EQ(why, "expected a number or a name (got '$')");
  EXPECT_EQ(at, 7u);
}

// tune and compare share the parser; each language says which atoms it has, where they stand
TEST(ExpressionTest, TuneAndCompareShareTheParserAndKeepTheirAtoms) {
  std::string why;
  std::size_t at = 0;
  // compare's checks gain the sums and parentheses tune's objectives have
  const auto check =
      ParseCheck("stsmc.rms_Lh_e_m + 0.001 <= 0.5 * (smc.rms_Lh_e_m + smc.rms_phi_e_rad)", why, at);
  ASSERT_TRUE(check.has_value()) << why;
  ControllerMetrics m;
  m["stsmc"]["rms_Lh_e_m"] = 0.01;
  m["smc"]["rms_Lh_e_m"] = 0.02;
  m["smc"]["rms_phi_e_rad"] = 0.04;
  double lhs = 0.0, rhs = 0.0;
  EXPECT_TRUE(EvaluateCheck(*check, m, lhs, rhs));
  EXPECT_DOUBLE_EQ(lhs, 0.011);
  EXPECT_DOUBLE_EQ(rhs, 0.03);
  m["smc"]["rms_phi_e_rad"] = INFINITY;  // a value that is not finite fails the check
  EXPECT_FALSE(EvaluateCheck(*check, m, lhs, rhs));
  // an aggregate is tune's, not a check's; a bare metric is a check's, not tune's
  EXPECT_FALSE(ParseCheck("mean(stsmc.rms_Lh_e_m) <= 1", why, at));
  EXPECT_EQ(why, "expected a number or controller.metric");
  EXPECT_FALSE(ParseObjective("stsmc.rms_Lh_e_m", why, at));
  EXPECT_NE(why.find("unknown function stsmc.rms_Lh_e_m"), std::string::npos) << why;
  // a distribution check's statistics are its own
  EXPECT_FALSE(ParseDistributionCheck("std(stsmc.rms_Lh_e_m) <= 1", why, at));
  EXPECT_EQ(why, "unknown statistic std: expected one of mean, median, iqm, p95, max");
  EXPECT_EQ(at, 0u);
  const auto d = ParseDistributionCheck("p95(stsmc.max_Lh_e_m) <= 2 * 0.45", why, at);
  ASSERT_TRUE(d.has_value()) << why;
  EXPECT_EQ(d->function, "p95");
  EXPECT_EQ(d->controller, "stsmc");
  EXPECT_EQ(d->metric, "max_Lh_e_m");
  EXPECT_DOUBLE_EQ(d->threshold, 0.9);
  EXPECT_FALSE(ParseDistributionCheck("1 + p95(stsmc.max_Lh_e_m) <= 1", why, at));
  EXPECT_NE(why.find("a statistic stands alone on the left"), std::string::npos) << why;
}

}  // namespace
}  // namespace twistbench
