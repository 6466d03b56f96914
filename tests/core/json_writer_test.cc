#include "flightid/core/json_writer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace flightid {
namespace {

TEST(JsonWriter, NestedContainersAndEscapes) {
  JsonWriter j;
  j.BeginObject()
      .Field("name", "a \"b\"\n")
      .Key("v")
      .BeginArray()
      .Number(1.5)
      .Number(NAN)
      .Int(3)
      .EndArray()
      .Key("empty")
      .BeginObject()
      .EndObject()
      .Field("ok", true)
      .EndObject();
  EXPECT_EQ(j.str(),
            "{\n  \"name\": \"a \\\"b\\\"\\n\",\n  \"v\": [\n    1.5,\n    "
            "null,\n    3\n  ],\n"
            "  \"empty\": {},\n  \"ok\": true\n}\n");
}

}  // namespace
}  // namespace flightid
