#pragma once

// GLSL programs built from files in the shader folder (shaders/ in the source tree, copied to
// build/shaders). Compile and link errors name the file and line.

#include <engine/error.h>
#include <engine/math.h>

#include "engine_gl/gl.h"

#include <filesystem>
#include <string>
#include <unordered_map>

namespace engine::gl {

// A shader that did not compile or link. what() has one line per problem, each
// "<file>:<line>: <message>" (or "<file>: ..." when the driver gives no line).
class ShaderError : public Error {
public:
    using Error::Error;
};

// Where the viewer finds its shaders when not told: $ENGINE_SHADER_DIR if set, else the
// "shaders" folder beside the executable's folder (build/bin -> build/shaders), else the
// source tree's shaders/ as configured.
std::filesystem::path defaultShaderFolder();

// Rewrites a driver's info log so that each message names `file` and the line in it. Knows
// Mesa's "0:LINE(COLUMN): ..." and the "0(LINE) : ..." form other drivers use.
std::string describeShaderLog(const std::string& log, const std::string& file);

class ShaderProgram {
public:
    ShaderProgram() = default;
    // Compiles folder/vertexFile and folder/fragmentFile and links them. Throws ShaderError
    // (compile or link problems) or engine::Error (a missing or unreadable file).
    ShaderProgram(const std::filesystem::path& folder, const std::string& vertexFile, const std::string& fragmentFile);
    ~ShaderProgram();
    ShaderProgram(ShaderProgram&& other) noexcept;
    ShaderProgram& operator=(ShaderProgram&& other) noexcept;
    ShaderProgram(const ShaderProgram&) = delete;
    ShaderProgram& operator=(const ShaderProgram&) = delete;

    void use() const { glUseProgram(id_); }
    GLuint id() const { return id_; }
    // -1 for uniforms the compiler removed; setting those is a no-op, as in OpenGL.
    GLint location(const std::string& name) const;

    void set(const std::string& name, int value) const { glUniform1i(location(name), value); }
    void set(const std::string& name, bool value) const { glUniform1i(location(name), value ? 1 : 0); }
    void set(const std::string& name, float value) const { glUniform1f(location(name), value); }
    void set(const std::string& name, const glm::vec2& v) const { glUniform2f(location(name), v.x, v.y); }
    void set(const std::string& name, const glm::vec3& v) const { glUniform3f(location(name), v.x, v.y, v.z); }
    void set(const std::string& name, const glm::vec4& v) const { glUniform4f(location(name), v.x, v.y, v.z, v.w); }
    void set(const std::string& name, const glm::mat3& m) const;
    void set(const std::string& name, const glm::mat4& m) const;

private:
    GLuint id_ = 0;
    mutable std::unordered_map<std::string, GLint> locations_;
};

}  // namespace engine::gl
