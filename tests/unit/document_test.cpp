// JSON parsing: the values, their file:line:column, and the errors for malformed text.

#include <engine/document.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

using engine::FileLoc;
using engine::SceneError;
using engine::Value;

namespace {

// The text of the SceneError that parsing `text` throws (fails the test if nothing is thrown).
std::string parseErrorOf(const std::string& text) {
    try {
        engine::parseJson(text, "t.json");
    } catch (const SceneError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no error for: " << text;
    return {};
}

void expectLoc(const FileLoc& loc, int line, int column) {
    EXPECT_EQ(loc.file, "t.json");
    EXPECT_EQ(loc.line, line);
    EXPECT_EQ(loc.column, column);
}

}  // namespace

TEST(Document, ParsesAllKindsInFileOrder) {
    Value v = engine::parseJson(R"({"b": true, "n": -1.5e2, "s": "x", "a": [1, null], "o": {}, "f": false})", "t.json");
    ASSERT_TRUE(v.isObject());
    ASSERT_EQ(v.members().size(), 6u);
    EXPECT_EQ(v.members()[0].first, "b");
    EXPECT_EQ(v.members()[5].first, "f");
    EXPECT_TRUE(v.find("b")->asBool());
    EXPECT_DOUBLE_EQ(v.find("n")->asNumber(), -150.0);
    EXPECT_EQ(v.find("s")->asString(), "x");
    ASSERT_EQ(v.find("a")->items().size(), 2u);
    EXPECT_TRUE(v.find("a")->items()[1].isNull());
    EXPECT_TRUE(v.find("o")->isObject());
    EXPECT_FALSE(v.find("f")->asBool());
    EXPECT_EQ(v.find("missing"), nullptr);
}

TEST(Document, LocatesEveryKindOfValue) {
    const std::string text =
        "{\n"
        "  \"num\": 12.5,\n"        // line 2: value at column 10
        "  \"str\": \"a\\\"b\",\n"  // line 3: "a\"b" at column 10
        "  \"arr\": [true, null],\n"
        "  \"obj\": {\"k\": 7}\n"
        "}";
    Value v = engine::parseJson(text, "t.json");
    expectLoc(v.loc(), 1, 1);
    expectLoc(v.find("num")->loc(), 2, 10);
    expectLoc(v.keyLoc(0), 2, 3);
    expectLoc(v.find("str")->loc(), 3, 10);
    EXPECT_EQ(v.find("str")->asString(), "a\"b");
    const Value* arr = v.find("arr");
    expectLoc(arr->loc(), 4, 10);
    expectLoc(arr->items()[0].loc(), 4, 11);
    expectLoc(arr->items()[1].loc(), 4, 17);
    const Value* obj = v.find("obj");
    expectLoc(obj->loc(), 5, 10);
    expectLoc(obj->keyLoc(0), 5, 11);
    expectLoc(obj->find("k")->loc(), 5, 16);
}

TEST(Document, NumberAtEndOfTextAndEscapedBackslashBeforeQuote) {
    Value n = engine::parseJson("  42", "t.json");
    expectLoc(n.loc(), 1, 3);
    EXPECT_DOUBLE_EQ(n.asNumber(), 42.0);
    // "x\\" ends with an escaped backslash, so the quote after it closes the string.
    Value v = engine::parseJson("[\"x\\\\\", \"y\"]", "t.json");
    EXPECT_EQ(v.items()[0].asString(), "x\\");
    expectLoc(v.items()[0].loc(), 1, 2);
    expectLoc(v.items()[1].loc(), 1, 9);
}

TEST(Document, ColumnsCountCodePoints) {
    // "é" is two bytes in UTF-8 but one column.
    Value v = engine::parseJson("{\"é\": 1}", "t.json");
    expectLoc(v.find("é")->loc(), 1, 7);
}

TEST(Document, SyntaxErrorIsLocated) {
    const std::string message = parseErrorOf("{\n  \"a\": 1\n  \"b\": 2\n}");
    EXPECT_NE(message.find("t.json:3:3:"), std::string::npos) << message;
    EXPECT_EQ(message.find("json.exception"), std::string::npos) << message;
}

TEST(Document, TrailingCommaIsNamed) {
    const std::string message = parseErrorOf("{\"a\": [1, 2,\n ]}");
    EXPECT_NE(message.find("t.json:2:2: trailing comma"), std::string::npos) << message;
}

TEST(Document, DuplicateKeyIsReportedAtTheSecond) {
    const std::string message = parseErrorOf("{\"a\": 1,\n \"a\": 2}");
    EXPECT_NE(message.find("t.json:2:2: duplicate key \"a\" (first written at line 1, column 2)"), std::string::npos)
        << message;
    // The same key in different objects is fine.
    EXPECT_NO_THROW(engine::parseJson(R"({"a": {"a": 1}, "b": {"a": 2}})", "t.json"));
}

TEST(Document, OverflowingNumberIsRejected) {
    const std::string message = parseErrorOf("{\"x\": 1e999}");
    EXPECT_NE(message.find("t.json:1:7: number is too large"), std::string::npos) << message;
    EXPECT_DOUBLE_EQ(engine::parseJson("1e308", "t.json").asNumber(), 1e308);
}

TEST(Document, EmptyAndTruncatedText) {
    EXPECT_NE(parseErrorOf("").find("t.json:1:1:"), std::string::npos);
    EXPECT_NE(parseErrorOf("{\"a\": [1, 2").find("t.json:1:12:"), std::string::npos);
    EXPECT_NE(parseErrorOf("{} x").find("t.json:1:4:"), std::string::npos);
}

TEST(Document, WrongKindAccessThrows) {
    Value v = engine::parseJson("{\"a\": 1}", "t.json");
    EXPECT_THROW(v.find("a")->asString(), engine::Error);
    EXPECT_THROW(v.items(), engine::Error);
}

TEST(Document, SetReplacesAndAppendAdds) {
    Value object = Value::makeObject();
    object.set("k", Value::makeNumber(1));
    object.set("k", Value::makeNumber(2));
    ASSERT_EQ(object.members().size(), 1u);
    EXPECT_DOUBLE_EQ(object.find("k")->asNumber(), 2.0);
    Value array = Value::makeArray({});
    array.append(Value::makeString("s"));
    EXPECT_EQ(array.items().at(0).asString(), "s");
}

TEST(Document, FileErrorsNameTheFile) {
    const std::filesystem::path missing = std::filesystem::temp_directory_path() / "engine_no_such_file.json";
    try {
        engine::parseJsonFile(missing);
        FAIL() << "no error";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
    }
    const std::filesystem::path file = std::filesystem::temp_directory_path() / "engine_document_test.json";
    { std::ofstream(file) << "{\n \"x\": [1, 2]\n}\n"; }
    Value v = engine::parseJsonFile(file);
    EXPECT_EQ(v.find("x")->loc().toString(), file.string() + ":2:7");
    std::filesystem::remove(file);
}

TEST(Document, ManyValuesOnOneLineKeepTheirColumns) {
    // Locations on one line are found incrementally; every value must still get its own,
    // after multi-byte characters too, and the next line starts again at column 1.
    const Value v = engine::parseJson("{\"a\": \"\u00fc\u00fc\", \"b\": 1, \"c\": [true, null],\n \"d\": 2}", "t.json");
    expectLoc(v.find("a")->loc(), 1, 7);
    expectLoc(v.find("b")->loc(), 1, 18);
    expectLoc(v.find("c")->items()[0].loc(), 1, 27);
    expectLoc(v.find("c")->items()[1].loc(), 1, 33);
    expectLoc(v.find("d")->loc(), 2, 7);
}
