#include "engine_gl/shader.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <cstring>
#include <sstream>
#include <unistd.h>
#include <utility>
#include <vector>

namespace engine::gl {

std::filesystem::path defaultShaderFolder() {
    if (const char* folder = std::getenv("ENGINE_SHADER_DIR"); folder && *folder) return folder;
    std::vector<char> buffer(4096);
    const ssize_t length = ::readlink("/proc/self/exe", buffer.data(), buffer.size() - 1);
    if (length > 0) {
        const std::filesystem::path beside =
            std::filesystem::path(std::string(buffer.data(), std::size_t(length))).parent_path().parent_path() / "shaders";
        if (std::filesystem::is_directory(beside)) return beside;
    }
    return ENGINE_SOURCE_SHADER_DIR;
}

namespace {

// Reads the digits at `text[at]` on, moving `at` past them; false if there are none.
bool readNumber(const std::string& text, std::size_t& at, std::string& number) {
    const std::size_t start = at;
    while (at < text.size() && std::isdigit(static_cast<unsigned char>(text[at]))) ++at;
    number = text.substr(start, at - start);
    return at > start;
}

bool expect(const std::string& text, std::size_t& at, char c) {
    if (at >= text.size() || text[at] != c) return false;
    ++at;
    return true;
}

void skipSpaces(const std::string& text, std::size_t& at) {
    while (at < text.size() && (text[at] == ' ' || text[at] == '\t')) ++at;
}

// "K:12(5): message" (Mesa) or "K(12) : message" (other drivers) -> "file:12:5: message",
// where file is the name of source string K.
std::string describeLine(const std::string& line, const std::vector<std::string>& files) {
    std::size_t at = 0;
    std::string source, lineNumber, column;
    skipSpaces(line, at);
    std::string file = files.empty() ? std::string("<shader>") : files.front();
    if (readNumber(line, at, source)) {
        const std::size_t index = std::size_t(std::stoul(source.substr(0, 6)));
        if (index < files.size()) file = files[index];
        const std::size_t afterSource = at;
        if (expect(line, at, ':') && readNumber(line, at, lineNumber) && expect(line, at, '(') &&
            readNumber(line, at, column) && expect(line, at, ')') && expect(line, at, ':')) {
            skipSpaces(line, at);
            return file + ":" + lineNumber + ":" + column + ": " + line.substr(at);
        }
        at = afterSource;
        if (expect(line, at, '(') && readNumber(line, at, lineNumber) && expect(line, at, ')')) {
            skipSpaces(line, at);
            if (expect(line, at, ':')) {
                skipSpaces(line, at);
                return file + ":" + lineNumber + ": " + line.substr(at);
            }
        }
    }
    return file + ": " + line.substr(line.find_first_not_of(" \t"));
}

}  // namespace

std::string describeShaderLog(const std::string& log, const std::vector<std::string>& files) {
    std::istringstream lines(log);
    std::string line, result;
    while (std::getline(lines, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.find_first_not_of(" \t") == std::string::npos) continue;
        result += describeLine(line, files) + "\n";
    }
    if (!result.empty()) result.pop_back();
    return result;
}

namespace {

std::string readShaderFile(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw Error("cannot read shader " + path.string() +
                    " (set --shader-dir or $ENGINE_SHADER_DIR to the folder with the viewer's .glsl files)");
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::string infoLog(GLuint object, bool program) {
    GLint length = 0;
    program ? glGetProgramiv(object, GL_INFO_LOG_LENGTH, &length) : glGetShaderiv(object, GL_INFO_LOG_LENGTH, &length);
    std::string log(std::size_t(std::max(length, 1)), '\0');
    program ? glGetProgramInfoLog(object, length, nullptr, log.data()) : glGetShaderInfoLog(object, length, nullptr, log.data());
    log.resize(std::strlen(log.c_str()));
    return log;
}

// The file's text with its #include lines replaced (see ShaderProgram), and `files` naming
// each source string for describeShaderLog. Includes do not nest.
std::string expandIncludes(const std::filesystem::path& path, const std::vector<InjectedSource>& injected,
                           std::vector<std::string>& files) {
    files = {path.string()};
    std::istringstream lines(readShaderFile(path));
    std::string line, result;
    int number = 0;
    while (std::getline(lines, line)) {
        ++number;
        const std::size_t start = line.find_first_not_of(" \t");
        if (start == std::string::npos || line.compare(start, 8, "#include") != 0) {
            result += line + "\n";
            continue;
        }
        const std::size_t open = line.find_first_of("\"<", start + 8);
        const std::size_t close = open == std::string::npos ? open : line.find_first_of("\">", open + 1);
        if (close == std::string::npos)
            throw ShaderError(path.string() + ":" + std::to_string(number) + ": malformed #include");
        const std::string name = line.substr(open + 1, close - open - 1);
        std::string text, displayName;
        if (line[open] == '"') {
            displayName = (path.parent_path() / name).string();
            text = readShaderFile(path.parent_path() / name);
        } else {
            auto it = std::find_if(injected.begin(), injected.end(), [&](const InjectedSource& s) { return s.name == name; });
            if (it == injected.end())
                throw ShaderError(path.string() + ":" + std::to_string(number) + ": nothing to include for <" + name + ">");
            displayName = it->displayName;
            text = it->text;
        }
        files.push_back(displayName);
        result += "#line 1 " + std::to_string(files.size() - 1) + "\n" + text;
        if (!text.empty() && text.back() != '\n') result += "\n";
        result += "#line " + std::to_string(number + 1) + " 0\n";
    }
    return result;
}

GLuint compile(GLenum stage, const std::filesystem::path& path, const std::vector<InjectedSource>& injected) {
    std::vector<std::string> files;
    const std::string source = expandIncludes(path, injected, files);
    const GLuint shader = glCreateShader(stage);
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        const std::string log = infoLog(shader, false);
        glDeleteShader(shader);
        throw ShaderError("shader compilation failed:\n" + describeShaderLog(log.empty() ? "unknown error" : log, files));
    }
    return shader;
}

}  // namespace

ShaderProgram::ShaderProgram(const std::filesystem::path& folder, const std::string& vertexFile,
                             const std::string& fragmentFile, const std::vector<InjectedSource>& injected) {
    const GLuint vertex = compile(GL_VERTEX_SHADER, folder / vertexFile, injected);
    GLuint fragment = 0;
    try {
        fragment = compile(GL_FRAGMENT_SHADER, folder / fragmentFile, injected);
    } catch (...) {
        glDeleteShader(vertex);
        throw;
    }
    id_ = glCreateProgram();
    glAttachShader(id_, vertex);
    glAttachShader(id_, fragment);
    glLinkProgram(id_);
    glDeleteShader(vertex);
    glDeleteShader(fragment);
    GLint ok = GL_FALSE;
    glGetProgramiv(id_, GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        const std::string log = infoLog(id_, true);
        glDeleteProgram(id_);
        id_ = 0;
        // Link errors concern the pair; name both files.
        throw ShaderError("shader link failed:\n" +
                          describeShaderLog(log, {(folder / vertexFile).string() + " + " + (folder / fragmentFile).string()}));
    }
}

ShaderProgram::~ShaderProgram() {
    if (id_) glDeleteProgram(id_);
}

ShaderProgram::ShaderProgram(ShaderProgram&& other) noexcept
    : id_(std::exchange(other.id_, 0)), locations_(std::move(other.locations_)) {}

ShaderProgram& ShaderProgram::operator=(ShaderProgram&& other) noexcept {
    if (this != &other) {
        if (id_) glDeleteProgram(id_);
        id_ = std::exchange(other.id_, 0);
        locations_ = std::move(other.locations_);
    }
    return *this;
}

GLint ShaderProgram::location(std::string_view name) const {
    auto it = locations_.find(name);
    if (it == locations_.end()) {
        std::string key(name);
        const GLint location = glGetUniformLocation(id_, key.c_str());
        it = locations_.emplace(std::move(key), location).first;
    }
    return it->second;
}

void setUniform(GLint location, const glm::mat3& m) { glUniformMatrix3fv(location, 1, GL_FALSE, glm::value_ptr(m)); }

void setUniform(GLint location, const glm::mat4& m) { glUniformMatrix4fv(location, 1, GL_FALSE, glm::value_ptr(m)); }

}  // namespace engine::gl
