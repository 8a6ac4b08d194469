// Fuzz target: the one expression language (tune objectives and constraints, compare checks):
// the parser on any text, as an expression and as a comparison, and the evaluator on whatever
// parses. Its depth and size bounds keep both from recursing far (docs/limits.md).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "sim/study/expression.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const twistbench::ExpressionLanguage any{.term = "a number or a name", .check = nullptr};
  std::string why;
  std::size_t offset = 0;
  if (const auto e = twistbench::Expression::Parse(text, any, why, offset)) {
    (void)e->Evaluate(
        [](const twistbench::Atom& atom) { return static_cast<double>(atom.name.size()) * 0.5; });
  } else if (offset > text.size()) {
    __builtin_trap();  // an error must point into the text
  }
  if (const auto c =
          twistbench::ParseComparison(text, any, twistbench::AllComparators(), why, offset)) {
    const auto one = [](const twistbench::Atom&) { return 1.0; };
    (void)twistbench::Holds(c->op, c->lhs.Evaluate(one), c->rhs.Evaluate(one));
  }
  return 0;
}
