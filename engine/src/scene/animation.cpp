// Keyframe evaluation for node transforms.

#include <engine/animation.h>

#include <algorithm>

namespace engine {

double keyInterpolation(double t0, double t1, double time, Interpolation mode) {
    if (mode == Interpolation::Step) return 0.0;
    const double s = std::clamp((time - t0) / (t1 - t0), 0.0, 1.0);
    return mode == Interpolation::Smooth ? s * s * (3.0 - 2.0 * s) : s;
}

glm::vec3 evaluateTrack(const Track<glm::vec3>& track, double time) {
    if (track.keys.empty()) return glm::vec3(0.0f);
    const KeySpan span = findKeySpan(track.keys, time, track.interpolation);
    const glm::vec3& a = track.keys[span.first].value;
    if (span.first + 1 >= track.keys.size() || span.s == 0.0) return a;
    const glm::vec3& b = track.keys[span.first + 1].value;
    return glm::mix(a, b, static_cast<float>(span.s));
}

glm::quat evaluateTrack(const Track<glm::quat>& track, double time) {
    if (track.keys.empty()) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
    const KeySpan span = findKeySpan(track.keys, time, track.interpolation);
    const glm::quat a = glm::normalize(track.keys[span.first].value);
    if (span.first + 1 >= track.keys.size() || span.s == 0.0) return a;
    glm::quat b = glm::normalize(track.keys[span.first + 1].value);
    // q and -q are the same rotation; pick the sign that makes the arc the short one.
    if (glm::dot(a, b) < 0.0f) b = -b;
    return glm::normalize(glm::slerp(a, b, static_cast<float>(span.s)));
}

Transform TransformAnimation::evaluate(const Transform& rest, double time) const {
    Transform result = rest;
    if (!translation.empty()) result.translation = translation.evaluate(time);
    if (!rotation.empty()) result.rotation = rotation.evaluate(time);
    if (!scale.empty()) result.scale = scale.evaluate(time);
    return result;
}

}  // namespace engine
