#pragma once

// GLSL programs built from files in the shader folder (shaders/ in the source tree, copied to
// build/shaders). Compile and link errors name the file and line.

#include <engine/error.h>
#include <engine/math.h>

#include "engine_gl/gl.h"

#include <filesystem>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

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

// Rewrites a driver's info log so that each message names the file and the line in it.
// files[k] is the name of source string k (as #line numbers them; 0: the shader's own file).
// Knows Mesa's "K:LINE(COLUMN): ..." and the "K(LINE) : ..." form other drivers use.
std::string describeShaderLog(const std::string& log, const std::vector<std::string>& files);

// Text a program takes at `#include <NAME>` instead of a file, e.g. a plugin's GLSL.
struct InjectedSource {
    std::string name;         // as written between < and >
    std::string displayName;  // how errors in it are named
    std::string text;
};

// Setting a uniform by location (-1, a uniform the compiler removed, is a no-op, as in
// OpenGL): what per-frame code uses with locations it resolved once per program.
inline void setUniform(GLint location, int value) { glUniform1i(location, value); }
inline void setUniform(GLint location, bool value) { glUniform1i(location, value ? 1 : 0); }
inline void setUniform(GLint location, float value) { glUniform1f(location, value); }
inline void setUniform(GLint location, const glm::vec2& v) { glUniform2f(location, v.x, v.y); }
inline void setUniform(GLint location, const glm::vec3& v) { glUniform3f(location, v.x, v.y, v.z); }
inline void setUniform(GLint location, const glm::vec4& v) { glUniform4f(location, v.x, v.y, v.z, v.w); }
void setUniform(GLint location, const glm::mat3& m);
void setUniform(GLint location, const glm::mat4& m);

class ShaderProgram {
public:
    ShaderProgram() = default;
    // Compiles folder/vertexFile and folder/fragmentFile and links them. A line
    // `#include "NAME"` takes folder/NAME in its place, `#include <NAME>` the injected source
    // of that name; errors in either are named by their own file and line. Throws ShaderError
    // (compile or link problems) or engine::Error (a missing or unreadable file).
    ShaderProgram(const std::filesystem::path& folder, const std::string& vertexFile, const std::string& fragmentFile,
                  const std::vector<InjectedSource>& injected = {});
    ~ShaderProgram();
    ShaderProgram(ShaderProgram&& other) noexcept;
    ShaderProgram& operator=(ShaderProgram&& other) noexcept;
    ShaderProgram(const ShaderProgram&) = delete;
    ShaderProgram& operator=(const ShaderProgram&) = delete;

    void use() const { glUseProgram(id_); }
    GLuint id() const { return id_; }
    // -1 for uniforms the compiler removed. Looked up once per name and program; later
    // lookups of the same name build no string.
    GLint location(std::string_view name) const;

    template <class Value>
    void set(std::string_view name, const Value& value) const {
        setUniform(location(name), value);
    }

private:
    // Heterogeneous lookup: find() takes the string_view as it is.
    struct NameHash {
        using is_transparent = void;
        std::size_t operator()(std::string_view name) const { return std::hash<std::string_view>{}(name); }
    };

    GLuint id_ = 0;
    mutable std::unordered_map<std::string, GLint, NameHash, std::equal_to<>> locations_;
};

}  // namespace engine::gl
