// Keyframe evaluation for node transforms.

#include <engine/animation.h>

#include <algorithm>

namespace engine {

KeySpan findKeySpan(const std::vector<double>& times, double time, Interpolation mode) {
    // Outside the keys a track holds its end value: span {0, 0} before the first key and
    // {last, 0} from the last key on (callers read keys[first] when first is the last key).
    if (times.empty() || time <= times.front()) return {0, 0.0};
    if (time >= times.back()) return {times.size() - 1, 0.0};
    // The last key at or before `time`; upper_bound finds the first key after it.
    const std::size_t next = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), time) - times.begin());
    const std::size_t first = next - 1;
    if (mode == Interpolation::Step) return {first, 0.0};
    double s = (time - times[first]) / (times[next] - times[first]);
    s = std::clamp(s, 0.0, 1.0);
    if (mode == Interpolation::Smooth) s = s * s * (3.0 - 2.0 * s);
    return {first, s};
}

namespace {

template <class T>
KeySpan spanOf(const Track<T>& track, double time) {
    std::vector<double> times;
    times.reserve(track.keys.size());
    for (const Keyframe<T>& key : track.keys) times.push_back(key.time);
    return findKeySpan(times, time, track.interpolation);
}

}  // namespace

glm::vec3 evaluateTrack(const Track<glm::vec3>& track, double time) {
    if (track.keys.empty()) return glm::vec3(0.0f);
    const KeySpan span = spanOf(track, time);
    const glm::vec3& a = track.keys[span.first].value;
    if (span.first + 1 >= track.keys.size() || span.s == 0.0) return a;
    const glm::vec3& b = track.keys[span.first + 1].value;
    return glm::mix(a, b, static_cast<float>(span.s));
}

glm::quat evaluateTrack(const Track<glm::quat>& track, double time) {
    if (track.keys.empty()) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
    const KeySpan span = spanOf(track, time);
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
