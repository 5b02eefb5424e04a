// parseRequestJson: what it keeps (valid documents, as nlohmann reads them) beside what it
// refuses (studio_security_test.cpp).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "studio/json_util.hpp"

namespace pickplace::studio {
namespace {

using nlohmann::json;

TEST(StudioSecurity, RequestJsonParserKeepsValidDocuments) {
  const auto document = parseRequestJson<nlohmann::ordered_json>(
      R"({"b": [1, {"c": null, "d": [true, 2.5, "x"]}], "a": -3, "e": {}})");
  ASSERT_TRUE(document) << document.error().message;
  EXPECT_EQ(document->dump(), R"({"b":[1,{"c":null,"d":[true,2.5,"x"]}],"a":-3,"e":{}})");
  EXPECT_EQ(*parseRequestJson<json>("18446744073709551615"), json(18446744073709551615ull));
  EXPECT_EQ(parseRequestJson<json>("{\"a\": 1} x").error().status, 400);
  EXPECT_NE(parseRequestJson<json>("[1,").error().message.find("not valid JSON (at byte"),
            std::string::npos);
  // The same key in two objects is fine.
  EXPECT_TRUE(parseRequestJson<json>(R"([{"a": 1}, {"a": 2}])"));
}

}  // namespace
}  // namespace pickplace::studio
