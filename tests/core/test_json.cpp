// core's strict JSON reader: every error names the file, the line and the key path; duplicate keys
// and runaway nesting are refused; numbers keep their kinds. And its writer, JsonOut, whose text
// the reader takes back value for value.
#include <gtest/gtest.h>

#include <cmath>

#include "gecco/core/json.hpp"
#include "support/errors.hpp"

using namespace gecco;

namespace {

// Lines of this text, counted by hand: 1 '{', 2 "suite", 3 "cells", 4 first cell, 5 second cell's
// '{', 6 its "n", 7 its "name", 8 ']', 9 '}'.
const char* kDoc = R"({
  "suite": "s",
  "cells": [
    {"n": 1, "name": "a"},
    {
      "n": 24
      , "name": "b"
    }
  ]
})";

}  // namespace

TEST(Json, EveryValueKnowsItsLineAndKeyPath) {
  const JsonValue root = JsonValue::parse(kDoc, "f.json");
  EXPECT_EQ(root.at("suite").line(), 2);
  EXPECT_EQ(root.at("cells")[0].at("name").line(), 4);
  const JsonValue n = root.at("cells")[1].at("n");
  // "24" is followed by the line's newline, which the lexer reads to end the number: still line 6.
  EXPECT_EQ(n.line(), 6);
  EXPECT_EQ(n.keyPath(), "cells[1].n");
  EXPECT_EQ(root.at("cells")[1].at("name").line(), 7);
  EXPECT_EQ(n.asInt(0, 100), 24);
  EXPECT_EQ(test::errorOf([&] { n.asString(); }), "f.json:6: key 'cells[1].n': expected a string");
}

TEST(Json, AMissingKeyNamesTheObjectsLineAndTheFullPath) {
  const JsonValue root = JsonValue::parse(kDoc, "f.json");
  EXPECT_EQ(test::errorOf([&] { root.at("cells")[1].at("successes"); }), "f.json:5: key 'cells[1].successes': missing");
  EXPECT_EQ(test::errorOf([&] { root.at("cells")[2]; }),
            "f.json:3: key 'cells': has 2 elements, element 2 asked for");
}

TEST(Json, ALineOfAJsonLinesFileCountsFromItsFirstLine) {
  const JsonValue rec = JsonValue::parse(R"({"seed": -1})", "run/trials.jsonl", 7);
  EXPECT_EQ(test::errorOf([&] { rec.at("seed").asUInt(10); }), "run/trials.jsonl:7: key 'seed': expected a non-negative integer");
}

TEST(Json, ASyntaxErrorNamesItsLineAndColumn) {
  EXPECT_EQ(test::errorOf([] { JsonValue::parse("{\n  \"a\": [1, 2 x]\n}", "bad.json"); }).substr(0, 42),
            "bad.json:2: JSON syntax error at column 14");
  EXPECT_EQ(test::errorOf([] { JsonValue::parse("{\"a\": 1}", "t.jsonl", 12); }), "(no error)");
  EXPECT_NE(test::errorOf([] { JsonValue::parse("{\"a\": 1", "t.jsonl", 12); }).find("t.jsonl:12: JSON syntax error"),
            std::string::npos);
  EXPECT_NE(test::errorOf([] { JsonValue::parse("", "empty.json"); }).find("empty.json:1: JSON syntax error"),
            std::string::npos);
  // Text after the document is an error, not ignored.
  EXPECT_NE(test::errorOf([] { JsonValue::parse("{} {}", "two.json"); }).find("two.json:1: JSON syntax error"),
            std::string::npos);
}

TEST(Json, AKeyGivenTwiceIsRefusedWhereverItIs) {
  EXPECT_EQ(test::errorOf([] { JsonValue::parse(R"({"a": 1, "a": 2})", "d.json"); }),
            "d.json:1: key 'a': key given twice in one object");
  EXPECT_EQ(test::errorOf([] { JsonValue::parse("{\"c\": [0, {\"x\": 1,\n \"x\": 2}]}", "d.json"); }),
            "d.json:2: key 'c[1].x': key given twice in one object");
}

TEST(Json, NestingDeeperThanTheLimitIsRefused) {
  const std::string ok = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_EQ(test::errorOf([&] { JsonValue::parse(ok, "deep.json"); }), "(no error)");
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_EQ(test::errorOf([&] { JsonValue::parse(deep, "deep.json"); }), "deep.json:1: JSON nested deeper than 64 levels");
}

TEST(Json, NumbersKeepTheirKindsAndNullReadsAsNaN) {
  const JsonValue v = JsonValue::parse(R"({"u": 18446744073709551615, "i": -3, "f": 2.5, "z": null, "s": "x"})", "n.json");
  EXPECT_EQ(v.at("u").asUInt(UINT64_MAX), 18446744073709551615ull);
  EXPECT_EQ(v.at("i").asInt(-10, 10), -3);
  EXPECT_EQ(v.at("f").asNumberOrNaN(), 2.5);
  EXPECT_TRUE(std::isnan(v.at("z").asNumberOrNaN()));
  EXPECT_EQ(test::errorOf([&] { v.at("f").asInt(0, 10); }), "n.json:1: key 'f': expected an integer in [0, 10]");
  EXPECT_EQ(test::errorOf([&] { v.at("i").asInt(0, 10); }), "n.json:1: key 'i': expected an integer in [0, 10]");
  EXPECT_EQ(test::errorOf([&] { v.at("u").asUInt(4294967295u); }), "n.json:1: key 'u': expected a non-negative integer");
  EXPECT_EQ(test::errorOf([&] { v.at("s").asNumberOrNaN(); }), "n.json:1: key 's': expected a number");
  EXPECT_EQ(v.keys(), (std::vector<std::string>{"u", "i", "f", "z", "s"}));  // file order
}

// JsonOut writes what JsonValue reads: members in the order set, integers as integers, doubles as
// the shortest text that reads back to the same bits, non-finite ones as null.
TEST(JsonOut, WritesInOrderAndEveryValueReadsBackAsWritten) {
  const double third = 1.0 / 3.0;
  JsonOut j = JsonOut::object();
  j.set("z", "last key first").set("n", 42u).set("neg", -7).set("zero", 0.0).set("third", third);
  j.set("nan", std::nan("")).set("yes", true).set("none", nullptr);
  j.set("names", std::vector<std::string>{"a", "b"}).set("levels", std::vector<double>{0.5, INFINITY});
  j.set("raw", JsonOut::parsed("[1,{\"k\":\"v\"}]"));
  j.set("n", 43u);  // set again: keeps its place
  const std::string text = j.dump();
  EXPECT_EQ(text,
            "{\"z\":\"last key first\",\"n\":43,\"neg\":-7,\"zero\":0.0,\"third\":0.3333333333333333,\"nan\":null,"
            "\"yes\":true,\"none\":null,\"names\":[\"a\",\"b\"],\"levels\":[0.5,null],\"raw\":[1,{\"k\":\"v\"}]}");
  const JsonValue back = JsonValue::parse(text, "written.json");
  EXPECT_EQ(back.keys().front(), "z");
  EXPECT_EQ(back.at("n").asUInt(100), 43u);
  EXPECT_EQ(back.at("neg").asInt(-10, 10), -7);
  EXPECT_EQ(back.at("third").asNumberOrNaN(), third);  // bit for bit
  EXPECT_TRUE(std::isnan(back.at("nan").asNumberOrNaN()));
  EXPECT_FALSE(back.hasFormat("z"));
  EXPECT_TRUE(JsonValue::parse("{\"format\": \"x\"}", "f.json").hasFormat("x"));
  EXPECT_EQ(JsonOut::object().set("a", JsonOut::array().push(1).push("two")).dump(2), "{\n  \"a\": [\n    1,\n    \"two\"\n  ]\n}");
  EXPECT_THROW(JsonOut::parsed("{not json"), Error);
}
