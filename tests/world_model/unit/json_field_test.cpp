// The JSON field reader shared by the scene, plan, robot config and perception config readers:
// one message format, "SOURCE: field 'PATH': WHAT", with the path of the field as written.
#include <gtest/gtest.h>

#include <string>

#include "json_field.h"

namespace octoclear::json_field {
namespace {

template <class F>
std::string messageOf(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(JsonField, MessagesNameTheFileThePathAndWhatWasExpected) {
  const Json j = parse(R"({"objects": [{"pose": {"x_m": 1}}, {"pose": {"x_m": "far"}}], "n": 300})", "s.json");
  Object top{Field(j, "s.json")};
  const std::vector<Field> objects = top.required("objects").items("objects");
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(Object(objects[0]).child("pose").number("x_m"), 1.0);
  EXPECT_EQ(messageOf([&] { Object(objects[1]).child("pose").number("x_m"); }),
            "s.json: field 'objects[1].pose.x_m': expected a number, got a string \"far\"");
  EXPECT_EQ(messageOf([&] { top.integer("n", 0, 255); }), "s.json: field 'n': expected an integer in [0, 255], got 300");
  EXPECT_EQ(messageOf([&] { Object(objects[0]).required("yaw"); }), "s.json: field 'objects[0].yaw': missing (required)");
  EXPECT_EQ(messageOf([&] { top.finish(); }), "");
  EXPECT_EQ(messageOf([&] { Object{Field(j, "s.json")}.only({"n"}); }),
            "s.json: field 'objects': unknown field (expected only: n)");
  EXPECT_EQ(messageOf([&] { Object{Field(j, "s.json")}.required("objects").at(0).withNote("object 4").fail("bad"); }),
            "s.json: object 4, field 'objects[0]': bad");
}

TEST(JsonField, TypesAndRangesAreCheckedBeforeConversion) {
  const Json j = parse(R"({"big": 4294967296, "neg": -1, "f": 3.5, "a": [1, 2], "s": [1]})", "t.json");
  const Field f(j, "t.json");
  Object o(f);
  EXPECT_NE(messageOf([&] { o.required("big").integer<int>(); }).find("field 'big': expected an integer in [-2147483648"),
            std::string::npos);
  EXPECT_EQ(messageOf([&] { o.required("neg").unsignedInteger(); }),
            "t.json: field 'neg': expected an unsigned 64-bit integer, got an integer -1");
  EXPECT_EQ(messageOf([&] { o.required("f").integer<int>(); }), "t.json: field 'f': expected an integer, got a number 3.5");
  EXPECT_EQ(messageOf([&] { o.required("a").numbers(3); }),
            "t.json: field 'a': expected an array of 3 numbers, got an array [1,2]");
  EXPECT_EQ(messageOf([&] { o.required("s").strings(); }), "t.json: field 's[0]': expected a string, got an integer 1");
  EXPECT_EQ(messageOf([&] { Object(Field(j["a"], "t.json")); }),
            "t.json: field '(top level)': expected a JSON object, got an array [1,2]");
  EXPECT_NE(messageOf([&] { parse("{\"x\": 1e999}", "u.json"); }).find("u.json:1: field 'x'"), std::string::npos);
  EXPECT_NE(messageOf([&] { parse("{\"x\": ", "u.json"); }).find("u.json: not valid JSON: parse error"), std::string::npos);
}

}  // namespace
}  // namespace octoclear::json_field
