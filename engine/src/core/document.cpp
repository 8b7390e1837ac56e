// JSON documents whose values remember their file:line:column.
//
// Parsing is nlohmann-json's SAX parser; this file only builds the Value tree and works
// out locations. nlohmann reports a byte offset for errors but nothing for values, so the
// input is read through an iterator that records how many bytes the lexer has consumed.
// When a SAX callback fires the lexer has just finished the value's token, so the token's
// start is found by scanning backwards from that point (see tokenStart()).
//
// Columns are 1-based and count UTF-8 code points, not bytes, so that they match what an
// editor shows on lines containing non-ASCII text.

#include <engine/document.h>

#include <nlohmann/json.hpp>

#include <cctype>
#include <fstream>
#include <iterator>
#include <sstream>
#include <unordered_map>

namespace engine {

// ---------------------------------------------------------------------------------------
// Value

Value Value::makeNull(FileLoc loc) {
    Value v;
    v.loc_ = std::move(loc);
    return v;
}

Value Value::makeBool(bool b, FileLoc loc) {
    Value v;
    v.kind_ = Kind::Bool;
    v.bool_ = b;
    v.loc_ = std::move(loc);
    return v;
}

Value Value::makeNumber(double x, FileLoc loc) {
    Value v;
    v.kind_ = Kind::Number;
    v.number_ = x;
    v.loc_ = std::move(loc);
    return v;
}

Value Value::makeString(std::string s, FileLoc loc) {
    Value v;
    v.kind_ = Kind::String;
    v.string_ = std::move(s);
    v.loc_ = std::move(loc);
    return v;
}

Value Value::makeArray(std::vector<Value> items, FileLoc loc) {
    Value v;
    v.kind_ = Kind::Array;
    v.items_ = std::move(items);
    v.loc_ = std::move(loc);
    return v;
}

Value Value::makeObject(FileLoc loc) {
    Value v;
    v.kind_ = Kind::Object;
    v.loc_ = std::move(loc);
    return v;
}

namespace {
[[noreturn]] void wrongKind(const Value& value, Value::Kind wanted) {
    throw Error(value.loc().toString() + ": internal error: value is " + value.describe() + ", not " +
                Value::describe(wanted));
}
}  // namespace

bool Value::asBool() const {
    if (kind_ != Kind::Bool) wrongKind(*this, Kind::Bool);
    return bool_;
}

double Value::asNumber() const {
    if (kind_ != Kind::Number) wrongKind(*this, Kind::Number);
    return number_;
}

const std::string& Value::asString() const {
    if (kind_ != Kind::String) wrongKind(*this, Kind::String);
    return string_;
}

const std::vector<Value>& Value::items() const {
    if (kind_ != Kind::Array) wrongKind(*this, Kind::Array);
    return items_;
}

const std::vector<std::pair<std::string, Value>>& Value::members() const {
    if (kind_ != Kind::Object) wrongKind(*this, Kind::Object);
    return members_;
}

const FileLoc& Value::keyLoc(std::size_t memberIndex) const {
    if (kind_ != Kind::Object) wrongKind(*this, Kind::Object);
    if (memberIndex >= keyLocs_.size()) throw Error("internal error: member index out of range");
    return keyLocs_[memberIndex];
}

const Value* Value::find(std::string_view key) const {
    if (kind_ != Kind::Object) wrongKind(*this, Kind::Object);
    for (const auto& [name, value] : members_)
        if (name == key) return &value;
    return nullptr;
}

void Value::set(std::string key, Value value, FileLoc keyLoc) {
    if (kind_ != Kind::Object) wrongKind(*this, Kind::Object);
    for (std::size_t i = 0; i < members_.size(); ++i) {
        if (members_[i].first == key) {
            members_[i].second = std::move(value);
            keyLocs_[i] = std::move(keyLoc);
            return;
        }
    }
    members_.emplace_back(std::move(key), std::move(value));
    keyLocs_.push_back(std::move(keyLoc));
}

void Value::append(Value value) {
    if (kind_ != Kind::Array) wrongKind(*this, Kind::Array);
    items_.push_back(std::move(value));
}

const char* Value::describe(Kind kind) {
    switch (kind) {
        case Kind::Null: return "null";
        case Kind::Bool: return "a boolean";
        case Kind::Number: return "a number";
        case Kind::String: return "a string";
        case Kind::Array: return "an array";
        case Kind::Object: return "an object";
    }
    return "an unknown value";
}

// ---------------------------------------------------------------------------------------
// Parsing

namespace {

// Maps byte offsets of a text to 1-based line:column (columns in UTF-8 code points).
class LineIndex {
public:
    LineIndex(std::string_view text, std::string fileName) : text_(text), file_(std::move(fileName)) {
        lineStarts_.push_back(0);
        for (std::size_t i = 0; i < text.size(); ++i)
            if (text[i] == '\n') lineStarts_.push_back(i + 1);
    }

    // The parser asks for increasing offsets, so counting code points resumes from the last
    // answer on the same line: a long single-line (minified) file stays linear, not quadratic.
    FileLoc locate(std::size_t offset) const {
        if (offset > text_.size()) offset = text_.size();
        // The last line starting at or before offset.
        std::size_t lo = 0, hi = lineStarts_.size();
        while (hi - lo > 1) {
            std::size_t mid = (lo + hi) / 2;
            if (lineStarts_[mid] <= offset) lo = mid; else hi = mid;
        }
        std::size_t from = lineStarts_[lo];
        int column = 1;
        if (lo == cursorLine_ && cursorOffset_ <= offset) {
            from = cursorOffset_;
            column = cursorColumn_;
        }
        for (std::size_t i = from; i < offset; ++i)
            if ((static_cast<unsigned char>(text_[i]) & 0xC0) != 0x80) ++column;  // skip continuation bytes
        cursorLine_ = lo, cursorOffset_ = offset, cursorColumn_ = column;
        return FileLoc{file_, static_cast<int>(lo) + 1, column};
    }

private:
    std::string_view text_;
    std::string file_;
    std::vector<std::size_t> lineStarts_;
    mutable std::size_t cursorLine_ = 0, cursorOffset_ = 0;
    mutable int cursorColumn_ = 1;
};

// An input iterator over the text that publishes how far the lexer has read.
class CountingIterator {
public:
    using iterator_category = std::input_iterator_tag;
    using value_type = char;
    using difference_type = std::ptrdiff_t;
    using pointer = const char*;
    using reference = const char&;

    CountingIterator(const char* p, const char* base, std::size_t* consumed)
        : p_(p), base_(base), consumed_(consumed) {}

    reference operator*() const { return *p_; }
    CountingIterator& operator++() {
        ++p_;
        *consumed_ = static_cast<std::size_t>(p_ - base_);
        return *this;
    }
    CountingIterator operator++(int) {
        CountingIterator old = *this;
        ++*this;
        return old;
    }
    bool operator==(const CountingIterator& other) const { return p_ == other.p_; }
    bool operator!=(const CountingIterator& other) const { return p_ != other.p_; }

private:
    const char* p_;
    const char* base_;
    std::size_t* consumed_;
};

bool isNumberChar(char c) {
    return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E';
}

using json = nlohmann::json;

class DocumentBuilder : public nlohmann::json_sax<json> {
public:
    DocumentBuilder(std::string_view text, const std::string& fileName)
        : text_(text), index_(text, fileName) {}

    std::size_t* consumedCounter() { return &consumed_; }

    bool null() override { return place(Value::makeNull(locate(consumed_ - 4))); }
    bool boolean(bool val) override { return place(Value::makeBool(val, locate(consumed_ - (val ? 4 : 5)))); }
    bool number_integer(number_integer_t val) override { return addNumber(static_cast<double>(val)); }
    bool number_unsigned(number_unsigned_t val) override { return addNumber(static_cast<double>(val)); }
    bool number_float(number_float_t val, const string_t&) override { return addNumber(val); }
    bool string(string_t& val) override { return place(Value::makeString(std::move(val), locate(stringStart()))); }
    bool binary(binary_t&) override { return true; }  // never produced by the JSON lexer

    bool start_object(std::size_t) override {
        Frame frame;
        frame.value = Value::makeObject(index_.locate(consumed_ - 1));
        stack_.push_back(std::move(frame));
        return true;
    }
    bool key(string_t& val) override {
        Frame& frame = stack_.back();
        FileLoc loc = index_.locate(stringStart());
        if (auto it = frame.keys.find(val); it != frame.keys.end()) {
            error_ = Diagnostic{loc, {}, "duplicate key \"" + val + "\" (first written at line " +
                                             std::to_string(it->second.line) + ", column " +
                                             std::to_string(it->second.column) + ")"};
            return false;
        }
        frame.keys.emplace(val, loc);
        frame.pendingKey = std::move(val);
        frame.pendingKeyLoc = std::move(loc);
        return true;
    }
    bool end_object() override { return closeContainer(); }

    bool start_array(std::size_t) override {
        Frame frame;
        frame.value = Value::makeArray({}, index_.locate(consumed_ - 1));
        stack_.push_back(std::move(frame));
        return true;
    }
    bool end_array() override { return closeContainer(); }

    // The last-token text is not used: in some states it spans several tokens.
    bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& ex) override {
        const std::size_t offset = errorStart(position, ex);
        error_ = Diagnostic{index_.locate(offset), {}, describeParseError(ex, offset)};
        return false;
    }

    // nlohmann's position is just past the last character the lexer read: the end of the
    // token it choked on, or the offending character inside one. Point at the token's start.
    std::size_t errorStart(std::size_t position, const nlohmann::detail::exception& ex) const {
        if (position == 0) return 0;
        std::size_t offset = std::min(position - 1, text_.size());
        if (offset == text_.size()) return offset;  // end of input
        auto isWordChar = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || isNumberChar(c); };
        // An invalid literal ("tru ") was rejected at the first character that did not fit.
        if (!isWordChar(text_[offset]) && offset > 0 && isWordChar(text_[offset - 1]) &&
            std::string_view(ex.what()).find("invalid literal") != std::string_view::npos)
            --offset;
        if (text_[offset] == '"' && std::string_view(ex.what()).find("invalid string") == std::string_view::npos)
            return stringStartBefore(offset);  // an unexpected string, read up to its closing quote
        if (isWordChar(text_[offset]))
            while (offset > 0 && isWordChar(text_[offset - 1])) --offset;
        return offset;
    }

    Value takeRoot() { return std::move(root_); }
    const Diagnostic& error() const { return error_; }

private:
    struct Frame {
        Value value;
        std::string pendingKey;
        FileLoc pendingKeyLoc;
        std::unordered_map<std::string, FileLoc> keys;  // for duplicate detection
    };

    // A string token ends at its closing quote; its opening quote is the previous quote not
    // escaped by an odd number of backslashes (a quote inside a JSON string is always escaped).
    std::size_t stringStart() const { return stringStartBefore(consumed_ - 1); }
    std::size_t stringStartBefore(std::size_t closingQuote) const {
        std::size_t i = closingQuote;
        while (i > 0) {
            --i;
            if (text_[i] != '"') continue;
            std::size_t backslashes = 0;
            while (backslashes < i && text_[i - 1 - backslashes] == '\\') ++backslashes;
            if (backslashes % 2 == 0) return i;
        }
        return 0;
    }

    // Numbers overflowing to infinity never get here: nlohmann reports them as parse errors.
    bool addNumber(double x) {
        // The lexer has read one character past the number (unless the text ends there).
        std::size_t end = consumed_;
        if (end > 0 && !isNumberChar(text_[end - 1])) --end;
        std::size_t start = end;
        while (start > 0 && isNumberChar(text_[start - 1])) --start;
        return place(Value::makeNumber(x, locate(start)));
    }

    FileLoc locate(std::size_t offset) const { return index_.locate(offset); }

    bool place(Value value) {
        if (stack_.empty()) {
            root_ = std::move(value);
            return true;
        }
        Frame& parent = stack_.back();
        if (parent.value.isObject()) {
            parent.value.set(std::move(parent.pendingKey), std::move(value), std::move(parent.pendingKeyLoc));
        } else {
            parent.value.append(std::move(value));
        }
        return true;
    }

    bool closeContainer() {
        Value done = std::move(stack_.back().value);
        stack_.pop_back();
        return place(std::move(done));
    }

    std::string describeParseError(const nlohmann::detail::exception& ex, std::size_t offset) const {
        std::string message = ex.what();
        // Drop nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 2: "
        // prefix; the location is reported in the engine's own format.
        if (message.rfind("[json.exception.", 0) == 0) {
            if (auto close = message.find("] "); close != std::string::npos) message.erase(0, close + 2);
        }
        if (message.rfind("parse error", 0) == 0) {
            if (auto colon = message.find(": "); colon != std::string::npos) message.erase(0, colon + 2);
        }
        // The location is given, so nlohmann's "; last read: '...'" only adds noise.
        if (auto lastRead = message.find("; last read: "); lastRead != std::string::npos) {
            const auto expected = message.find("; expected", lastRead + 1);
            message.erase(lastRead, expected == std::string::npos ? std::string::npos : expected - lastRead);
        }
        if (ex.id == 406) return "number is too large (" + message + ")";
        // JSON forbids a comma before '}' or ']'; say so rather than "unexpected '}'".
        if (offset < text_.size() && (text_[offset] == '}' || text_[offset] == ']')) {
            std::size_t i = offset;
            while (i > 0 && std::isspace(static_cast<unsigned char>(text_[i - 1]))) --i;
            if (i > 0 && text_[i - 1] == ',')
                return std::string("trailing comma before '") + text_[offset] + "' (JSON does not allow one)";
        }
        return message;
    }

    std::string_view text_;
    LineIndex index_;
    std::size_t consumed_ = 0;
    std::vector<Frame> stack_;
    Value root_;
    Diagnostic error_;
};

}  // namespace

Value parseJson(std::string_view text, const std::string& fileName) {
    DocumentBuilder builder(text, fileName);
    std::size_t* consumed = builder.consumedCounter();
    CountingIterator first(text.data(), text.data(), consumed);
    CountingIterator last(text.data() + text.size(), text.data(), consumed);
    if (!json::sax_parse(first, last, &builder)) throw SceneError(builder.error());
    return builder.takeRoot();
}

Value parseJsonFile(const std::filesystem::path& path) {
    const std::string name = path.string();
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw SceneError(Diagnostic{{name, 0, 0}, {}, "is a folder, not a JSON file"});
    std::ifstream in(path, std::ios::binary);
    if (!in) throw SceneError(Diagnostic{{name, 0, 0}, {}, "cannot open file (missing or unreadable)"});
    std::ostringstream contents;
    contents << in.rdbuf();
    if (in.bad()) throw SceneError(Diagnostic{{name, 0, 0}, {}, "cannot read file"});
    return parseJson(contents.str(), name);
}

}  // namespace engine
