#pragma once

// Keyframe tracks for node transforms. Keys need not be evenly spaced. Before the first key
// and after the last a track holds its end value.

#include <engine/api.h>
#include <engine/math.h>

#include <algorithm>
#include <functional>
#include <vector>

namespace engine {

enum class Interpolation {
    Step,    // hold each key's value until the next key
    Linear,  // LERP for vectors, SLERP (shortest arc) for rotations
    Smooth,  // ease-in/ease-out: linear/SLERP with the parameter remapped by 3s^2 - 2s^3
};

template <class T>
struct Keyframe {
    double time = 0.0;  // seconds
    T value{};
};

template <class T>
struct Track {
    std::vector<Keyframe<T>> keys;  // strictly increasing times
    Interpolation interpolation = Interpolation::Linear;

    bool empty() const { return keys.empty(); }
    T evaluate(double time) const;
};

// Index of the key interval containing `time` and the interpolation parameter in [0, 1];
// shared by every track type.
struct KeySpan {
    std::size_t first = 0;
    double s = 0.0;
};

// The interpolation parameter of `time` between two keys at t0 < t1, shaped by the mode.
ENGINE_API double keyInterpolation(double t0, double t1, double time, Interpolation mode);

// Searches the keys' times in place: tracks are evaluated every frame, so this must not
// allocate (tests/allocation checks that evaluation does not).
template <class T>
KeySpan findKeySpan(const std::vector<Keyframe<T>>& keys, double time, Interpolation mode) {
    // Outside the keys a track holds its end value: span {0, 0} before the first key and
    // {last, 0} from the last key on (callers read keys[first] when first is the last key).
    if (keys.empty() || time <= keys.front().time) return {0, 0.0};
    if (time >= keys.back().time) return {keys.size() - 1, 0.0};
    // The last key at or before `time`; upper_bound finds the first key after it.
    const auto after = std::ranges::upper_bound(keys, time, std::ranges::less{}, &Keyframe<T>::time);
    const std::size_t first = static_cast<std::size_t>(after - keys.begin()) - 1;
    return {first, keyInterpolation(keys[first].time, keys[first + 1].time, time, mode)};
}

ENGINE_API glm::vec3 evaluateTrack(const Track<glm::vec3>& track, double time);
ENGINE_API glm::quat evaluateTrack(const Track<glm::quat>& track, double time);

template <>
inline glm::vec3 Track<glm::vec3>::evaluate(double time) const { return evaluateTrack(*this, time); }
template <>
inline glm::quat Track<glm::quat>::evaluate(double time) const { return evaluateTrack(*this, time); }

// An animated TRS transform; an empty track leaves that part at the node's rest value.
struct ENGINE_API TransformAnimation {
    Track<glm::vec3> translation;
    Track<glm::quat> rotation;
    Track<glm::vec3> scale;

    bool empty() const { return translation.empty() && rotation.empty() && scale.empty(); }
    Transform evaluate(const Transform& rest, double time) const;
};

}  // namespace engine
