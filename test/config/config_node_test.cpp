#include "seactl/config/config_node.h"

#include <gtest/gtest.h>

namespace seactl::config {
namespace {

Node yaml(const std::string& text) { return Node::parse(text, "t.yaml"); }

std::string error_of(auto&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ConfigNode, ReadsNestedNumbersWithTheirPath) {
  const Node n = yaml("a:\n  b: 2.5\n  c: [1, 2, 3]\n");
  EXPECT_DOUBLE_EQ(n.at("a").number("b", Range::positive("m")), 2.5);
  EXPECT_EQ(n.at("a").numbers("c", 3, Range::any("")).at(2), 3.0);
  EXPECT_EQ(n.at("a").at("b").key_path(), "a.b");
}

TEST(ConfigNode, RejectsNonFiniteAndTrailingGarbage) {
  const Node n = yaml("x: .nan\ny: .inf\nz: 3.0abc\n");
  EXPECT_NE(error_of([&] { n.number("x", Range::any("")); }).find("t.yaml: key 'x'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { n.number("y", Range::any("")); }).find("a finite number"),
            std::string::npos);
  EXPECT_NE(error_of([&] { n.number("z", Range::any("")); }).find("got '3.0abc'"),
            std::string::npos);
}

TEST(ConfigNode, RangeBoundsAreExplained) {
  const Node n = yaml("p: 0\nq: 2\n");
  EXPECT_NE(error_of([&] {
              n.number("p", Range::positive("kg"));
            }).find("expected a positive finite number [kg], got '0'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { n.number("q", Range::closed(0, 1, "-")); }).find("in [0, 1]"),
            std::string::npos);
}

TEST(ConfigNode, MissingAndUnknownKeys) {
  const Node n = yaml("a: 1\nb: 2\n");
  EXPECT_NE(error_of([&] { n.at("c"); }).find("key 'c': missing"), std::string::npos);
  EXPECT_NE(error_of([&] { n.expect_keys({"a"}); }).find("key 'b': unknown key"),
            std::string::npos);
}

TEST(ConfigNode, MatrixShapeIsChecked) {
  const Node n = yaml("m: [[1, 2], [3]]\n");
  EXPECT_NE(error_of([&] { n.matrix("m", 2, 2, Range::any("")); }).find("m[1]"), std::string::npos);
}

TEST(ConfigNode, IntegersAndBooleansAreStrict) {
  const Node n = yaml("i: 2.5\nb: yes\n");
  EXPECT_NE(error_of([&] { n.integer("i", 0, 9); }).find("an integer in [0, 9]"),
            std::string::npos);
  EXPECT_NE(error_of([&] { n.boolean("b"); }).find("true or false"), std::string::npos);
}

}  // namespace
}  // namespace seactl::config
