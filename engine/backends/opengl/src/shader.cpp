#include "engine_gl/shader.h"

#include <glm/gtc/type_ptr.hpp>

#include <cstdlib>
#include <fstream>
#include <cstring>
#include <regex>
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

std::string describeShaderLog(const std::string& log, const std::string& file) {
    static const std::regex mesa(R"(^\s*\d+:(\d+)\((\d+)\):\s*(.*)$)");  // 0:12(5): error: ...
    static const std::regex other(R"(^\s*\d+\((\d+)\)\s*:\s*(.*)$)");    // 0(12) : error C0000: ...
    std::istringstream lines(log);
    std::string line, result;
    while (std::getline(lines, line)) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::smatch match;
        if (std::regex_match(line, match, mesa)) {
            result += file + ":" + match[1].str() + ":" + match[2].str() + ": " + match[3].str() + "\n";
        } else if (std::regex_match(line, match, other)) {
            result += file + ":" + match[1].str() + ": " + match[2].str() + "\n";
        } else {
            result += file + ": " + line + "\n";
        }
    }
    if (!result.empty() && result.back() == '\n') result.pop_back();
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

GLuint compile(GLenum stage, const std::filesystem::path& path) {
    const std::string source = readShaderFile(path);
    const GLuint shader = glCreateShader(stage);
    const char* text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = GL_FALSE;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        const std::string log = infoLog(shader, false);
        glDeleteShader(shader);
        throw ShaderError("shader compilation failed:\n" + describeShaderLog(log.empty() ? "unknown error" : log, path.string()));
    }
    return shader;
}

}  // namespace

ShaderProgram::ShaderProgram(const std::filesystem::path& folder, const std::string& vertexFile,
                             const std::string& fragmentFile) {
    const GLuint vertex = compile(GL_VERTEX_SHADER, folder / vertexFile);
    GLuint fragment = 0;
    try {
        fragment = compile(GL_FRAGMENT_SHADER, folder / fragmentFile);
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
                          describeShaderLog(log, (folder / vertexFile).string() + " + " + (folder / fragmentFile).string()));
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

GLint ShaderProgram::location(const std::string& name) const {
    auto it = locations_.find(name);
    if (it == locations_.end()) it = locations_.emplace(name, glGetUniformLocation(id_, name.c_str())).first;
    return it->second;
}

void ShaderProgram::set(const std::string& name, const glm::mat3& m) const {
    glUniformMatrix3fv(location(name), 1, GL_FALSE, glm::value_ptr(m));
}

void ShaderProgram::set(const std::string& name, const glm::mat4& m) const {
    glUniformMatrix4fv(location(name), 1, GL_FALSE, glm::value_ptr(m));
}

}  // namespace engine::gl
