#include "animation_jobs.h"
#include "rotation_math.h"

#include <algorithm>
#include <cmath>

namespace character {

namespace {

glm::vec3 xyz(const glm::vec4& v) { return {v.x, v.y, v.z}; }
glm::quat asQuat(const glm::vec4& v) { return {v.w, v.x, v.y, v.z}; }

// q divided by its length (non-zero here: a sum of quaternions in one hemisphere).
glm::quat unit(const glm::quat& q) { return q * (1.0f / std::sqrt(glm::dot(q, q))); }

// Shortest-arc spherical interpolation, normalised. Close to parallel quaternions fall back to
// a normalised lerp, where sin(theta) would lose the precision of the division. sin(theta) is
// sqrt(1 - cos^2): theta is in [0, pi/2] once b is in a's hemisphere.
glm::quat slerp(const glm::quat& a, glm::quat b, float s) {
    float cosTheta = glm::dot(a, b);
    if (cosTheta < 0.0f) {
        b = -b;
        cosTheta = -cosTheta;
    }
    if (cosTheta > 0.9995f) return unit(a * (1.0f - s) + b * s);
    const float theta = std::acos(cosTheta);
    const float inverseSin = 1.0f / std::sqrt(1.0f - cosTheta * cosTheta);
    return unit(a * (std::sin((1.0f - s) * theta) * inverseSin) + b * (std::sin(s * theta) * inverseSin));
}

// Cubic Hermite between values p0, p1 with out-tangent m0 of the first key and in-tangent m1
// of the second, both already scaled by the interval's length (glTF's CUBICSPLINE).
template <class T>
T hermite(const T& p0, const T& m0, const T& p1, const T& m1, float s) {
    const float s2 = s * s, s3 = s2 * s;
    return (2.0f * s3 - 3.0f * s2 + 1.0f) * p0 + (s3 - 2.0f * s2 + s) * m0 + (-2.0f * s3 + 3.0f * s2) * p1 + (s3 - s2) * m1;
}

// Where `time` falls among `count` increasing key times: between key `key` and the next at
// parameter s, or exactly on key `key` when between is false (before the first key, after the
// last, or between keys closer than float resolution).
struct KeyInterval {
    std::uint32_t key = 0;
    float s = 0.0f;
    float dt = 0.0f;
    bool between = false;
};

KeyInterval locate(const float* times, std::uint32_t count, float time) {
    if (time <= times[0]) return {};
    if (time >= times[count - 1]) return {count - 1};
    const auto k = std::uint32_t(std::upper_bound(times, times + count, time) - times) - 1;
    const float dt = times[k + 1] - times[k];
    if (!(dt > 0.0f)) return {k + 1};
    return {k, (time - times[k]) / dt, dt, true};
}

// A channel's value at `time`, as a vec4 (xyz, or a quaternion's x, y, z, w).
glm::vec4 sampleChannel(const Clip& clip, const Channel& channel, float time) {
    const glm::vec4* values = clip.values.data() + channel.firstValue;
    const bool cubic = channel.interpolation == Interpolation::CubicSpline;
    // The value of key k: for CubicSpline the middle of its (in-tangent, value, out-tangent).
    auto value = [&](std::uint32_t k) { return cubic ? values[3 * k + 1] : values[k]; };
    const KeyInterval at = locate(clip.times.data() + channel.firstKey, channel.keyCount, time);
    const std::uint32_t k = at.key;
    if (!at.between || channel.interpolation == Interpolation::Step) return value(k);
    if (!cubic) {
        if (channel.target == ChannelTarget::Rotation) {
            const glm::quat q = slerp(asQuat(values[k]), asQuat(values[k + 1]), at.s);
            return {q.x, q.y, q.z, q.w};
        }
        return values[k] + (values[k + 1] - values[k]) * at.s;
    }
    glm::vec4 v = hermite(values[3 * k + 1], at.dt * values[3 * k + 2], values[3 * k + 4], at.dt * values[3 * k + 3], at.s);
    if (channel.target == ChannelTarget::Rotation) v = glm::normalize(v);
    return v;
}

// A weight channel's `count` weights at `time`, into out.
void sampleWeights(const Clip& clip, const WeightChannel& channel, float time, std::span<float> out) {
    const float* values = clip.weights.data() + channel.firstValue;
    const std::uint32_t n = channel.count;
    const bool cubic = channel.interpolation == Interpolation::CubicSpline;
    // Per key: n values, or n in-tangents, n values and n out-tangents.
    const std::uint32_t stride = cubic ? 3 * n : n, valueOffset = cubic ? n : 0;
    const KeyInterval at = locate(clip.times.data() + channel.firstKey, channel.keyCount, time);
    const float* first = values + at.key * stride;
    for (std::uint32_t i = 0; i < n; ++i) {
        if (!at.between || channel.interpolation == Interpolation::Step) {
            out[i] = first[valueOffset + i];
        } else if (!cubic) {
            out[i] = first[i] + (first[n + i] - first[i]) * at.s;
        } else {
            const float* next = first + stride;
            out[i] = hermite(first[n + i], at.dt * first[2 * n + i], next[n + i], at.dt * next[i], at.s);
        }
    }
}

}  // namespace

float clipTime(const Clip& clip, double time, const Playback& playback) {
    const double local = time * double(playback.speed);
    const double duration = clip.duration();
    if (!playback.loop || duration <= 0.0) return float(std::clamp(double(clip.start) + local, double(clip.start), double(clip.end)));
    const double wrapped = local - duration * std::floor(local / duration);
    return float(double(clip.start) + wrapped);
}

std::pair<float, float> synchronisedClipTimes(const Clip& a, const Clip& b, float beta, double time, float speed) {
    const double cycle = (1.0 - beta) * a.duration() + double(beta) * b.duration();
    if (cycle <= 0.0) return {a.start, b.start};
    const double phases = time * double(speed) / cycle;
    const double phase = phases - std::floor(phases);
    return {float(a.start + phase * a.duration()), float(b.start + phase * b.duration())};
}

float crossFadeWeight(double time, double start, double duration) {
    if (duration <= 0.0) return time >= start ? 1.0f : 0.0f;
    const double s = std::clamp((time - start) / duration, 0.0, 1.0);
    return float(s * s * (3.0 - 2.0 * s));
}

bool SamplingJob::validate() const {
    if (clip == nullptr || rest.size() != output.size() || !std::isfinite(time)) return false;
    for (const Channel& channel : clip->channels) {
        const std::size_t valuesPerKey = channel.interpolation == Interpolation::CubicSpline ? 3 : 1;
        if (channel.joint >= output.size() || channel.keyCount == 0 ||
            std::size_t(channel.firstKey) + channel.keyCount > clip->times.size() ||
            channel.firstValue + valuesPerKey * channel.keyCount > clip->values.size())
            return false;
    }
    return true;
}

bool SamplingJob::run() const {
    if (!validate()) return false;
    std::copy(rest.begin(), rest.end(), output.begin());
    for (const Channel& channel : clip->channels) {
        const glm::vec4 v = sampleChannel(*clip, channel, time);
        JointTransform& joint = output[channel.joint];
        switch (channel.target) {
        case ChannelTarget::Translation: joint.translation = xyz(v); break;
        case ChannelTarget::Rotation: joint.rotation = asQuat(v); break;
        case ChannelTarget::Scale: joint.scale = xyz(v); break;
        }
    }
    return true;
}

const WeightChannel* MorphWeightsJob::channel() const {
    if (clip == nullptr) return nullptr;
    for (const WeightChannel& c : clip->weightChannels)
        if (c.joint == joint) return &c;
    return nullptr;
}

bool MorphWeightsJob::validate() const {
    if (defaults.size() != output.size() || (clip && !std::isfinite(time))) return false;
    const WeightChannel* c = channel();
    if (c == nullptr) return true;
    const std::size_t perKey = c->interpolation == Interpolation::CubicSpline ? 3 : 1;
    return c->count == output.size() && c->keyCount > 0 && std::size_t(c->firstKey) + c->keyCount <= clip->times.size() &&
           c->firstValue + perKey * c->count * c->keyCount <= clip->weights.size();
}

bool MorphWeightsJob::run() const {
    if (!validate()) return false;
    if (const WeightChannel* c = channel()) sampleWeights(*clip, *c, time, output);
    else std::copy(defaults.begin(), defaults.end(), output.begin());
    return true;
}

bool MorphJob::validate() const {
    if (targets == nullptr || weights.size() != targets->count) return false;
    const std::size_t n = positions.size();
    if (outPositions.size() != n || targets->positionDeltas.size() != targets->count * n) return false;
    if (normals.size() != outNormals.size() || (!normals.empty() && normals.size() != n)) return false;
    return targets->normalDeltas.empty() || targets->normalDeltas.size() == targets->positionDeltas.size();
}

bool MorphJob::run() const {
    if (!validate()) return false;
    const std::size_t n = positions.size();
    std::copy(positions.begin(), positions.end(), outPositions.begin());
    std::copy(normals.begin(), normals.end(), outNormals.begin());
    const bool withNormals = !normals.empty() && !targets->normalDeltas.empty();
    for (std::uint32_t t = 0; t < targets->count; ++t) {
        const float w = weights[t];
        if (w == 0.0f) continue;
        const glm::vec3* dp = targets->positionDeltas.data() + t * n;
        for (std::size_t v = 0; v < n; ++v) outPositions[v] += w * dp[v];
        if (!withNormals) continue;
        const glm::vec3* dn = targets->normalDeltas.data() + t * n;
        for (std::size_t v = 0; v < n; ++v) outNormals[v] += w * dn[v];
    }
    if (withNormals)
        for (glm::vec3& normal : outNormals)
            if (const float length2 = glm::dot(normal, normal); length2 > 0.0f) normal /= std::sqrt(length2);
    return true;
}

namespace {

bool layersValid(std::span<const BlendLayer> layers, std::size_t joints) {
    for (const BlendLayer& layer : layers) {
        if (layer.pose.size() != joints || !std::isfinite(layer.weight) || layer.weight < 0.0f) return false;
        if (!layer.jointWeights.empty() && layer.jointWeights.size() != joints) return false;
        for (float w : layer.jointWeights)
            if (!std::isfinite(w) || w < 0.0f) return false;
    }
    return true;
}

float weightAt(const BlendLayer& layer, std::size_t joint) {
    return layer.jointWeights.empty() ? layer.weight : layer.weight * layer.jointWeights[joint];
}

// The unit quaternion `w` of the way from the identity to q (q itself at w = 1), by a
// normalised lerp on q's side of the identity.
glm::quat towards(const glm::quat& q, float w) {
    if (w == 1.0f) return q;
    const glm::quat near = q.w < 0.0f ? -q : q;
    return glm::normalize(glm::quat(1.0f - w + w * near.w, w * near.x, w * near.y, w * near.z));
}

}  // namespace

bool BlendingJob::validate() const {
    return rest.size() == output.size() && layersValid(layers, output.size()) && layersValid(additive, output.size());
}

bool BlendingJob::run() const {
    if (!validate()) return false;
    for (std::size_t j = 0; j < output.size(); ++j) {
        const BlendLayer* only = nullptr;
        std::size_t contributing = 0;
        float total = 0.0f;
        for (const BlendLayer& layer : layers)
            if (const float w = weightAt(layer, j); w > 0.0f) {
                only = &layer;
                ++contributing;
                total += w;
            }
        if (contributing <= 1) {
            output[j] = only ? only->pose[j] : rest[j];
        } else {
            glm::vec3 translation(0.0f), scale(0.0f);
            glm::quat rotation(0.0f, 0.0f, 0.0f, 0.0f);
            const glm::quat* reference = nullptr;
            for (const BlendLayer& layer : layers) {
                const float weight = weightAt(layer, j);
                if (weight <= 0.0f) continue;
                const JointTransform& pose = layer.pose[j];
                const float w = weight / total;
                translation += w * pose.translation;
                scale += w * pose.scale;
                // q and -q are the same rotation: add each in the hemisphere of the first.
                if (!reference) reference = &pose.rotation;
                rotation += (glm::dot(*reference, pose.rotation) < 0.0f ? -w : w) * pose.rotation;
            }
            output[j] = {translation, glm::normalize(rotation), scale};
        }
        for (const BlendLayer& layer : additive) {
            const float w = weightAt(layer, j);
            if (w <= 0.0f) continue;
            const JointTransform& difference = layer.pose[j];
            JointTransform& out = output[j];
            out.translation += w * difference.translation;
            out.rotation = glm::normalize(out.rotation * towards(difference.rotation, w));
            out.scale *= w == 1.0f ? difference.scale : glm::vec3(1.0f) + w * (difference.scale - glm::vec3(1.0f));
        }
    }
    return true;
}

bool AdditiveDifferenceJob::validate() const {
    if (reference.size() != pose.size() || output.size() != pose.size()) return false;
    return std::all_of(reference.begin(), reference.end(),
                       [](const JointTransform& r) { return r.scale.x != 0.0f && r.scale.y != 0.0f && r.scale.z != 0.0f; });
}

bool AdditiveDifferenceJob::run() const {
    if (!validate()) return false;
    for (std::size_t j = 0; j < pose.size(); ++j) {
        const JointTransform &p = pose[j], &r = reference[j];
        output[j] = {p.translation - r.translation, glm::normalize(glm::conjugate(r.rotation) * p.rotation), p.scale / r.scale};
    }
    return true;
}

bool jointMask(const Skeleton& skeleton, std::span<const std::uint32_t> roots, std::span<float> mask) {
    if (mask.size() != skeleton.size()) return false;
    if (std::any_of(roots.begin(), roots.end(), [&](std::uint32_t root) { return root >= skeleton.size(); })) return false;
    std::fill(mask.begin(), mask.end(), 0.0f);
    for (std::uint32_t root : roots) mask[root] = 1.0f;
    for (std::size_t j = 0; j < skeleton.size(); ++j)
        if (const int parent = skeleton.parents[j]; parent >= 0 && parent < int(j) && mask[std::size_t(parent)] == 1.0f) mask[j] = 1.0f;
    return true;
}

bool LocalToModelJob::validate() const {
    if (skeleton == nullptr || locals.size() != skeleton->size() || models.size() != skeleton->size()) return false;
    for (std::size_t j = 0; j < skeleton->size(); ++j)
        if (skeleton->parents[j] >= int(j)) return false;
    return true;
}

bool LocalToModelJob::run() const {
    if (!validate()) return false;
    for (std::size_t j = 0; j < locals.size(); ++j) {
        const int parent = skeleton->parents[j];
        models[j] = (parent < 0 ? root : models[std::size_t(parent)]) * toMatrix(locals[j]);
    }
    return true;
}

bool TwoBoneIkJob::validate() const {
    if (!rootRotation || !midRotation || !newMid || !newEnd) return false;
    if (!allFinite(root) || !allFinite(mid) || !allFinite(end) || !allFinite(target) || !allFinite(pole)) return false;
    return glm::length(mid - root) > 0.0f && glm::length(end - mid) > 0.0f;
}

namespace {

// A unit vector perpendicular to unit `u`, towards `towards` where that is not parallel to u.
glm::vec3 perpendicularTowards(const glm::vec3& u, const glm::vec3& towards, const glm::vec3& fallback) {
    for (const glm::vec3& candidate : {towards, fallback, glm::vec3(0, 0, 1), glm::vec3(0, 1, 0)}) {
        const glm::vec3 v = candidate - glm::dot(candidate, u) * u;
        if (glm::dot(v, v) > 1e-10f * std::max(1.0f, glm::dot(candidate, candidate))) return glm::normalize(v);
    }
    return glm::vec3(1, 0, 0);  // unreachable: not all of the last three are parallel to u
}

}  // namespace

bool TwoBoneIkJob::run() const {
    if (!validate()) return false;
    const float l1 = glm::length(mid - root), l2 = glm::length(end - mid);
    const glm::vec3 toTarget = target - root;
    const float wanted = glm::length(toTarget);
    const float reach = l1 + l2, fold = std::abs(l1 - l2);
    const float d = std::clamp(wanted, fold, reach);
    if (reached) *reached = wanted <= reach && wanted >= fold;
    // The chain's new direction: towards the target, or its current one if the target is the root.
    const glm::vec3 u = glm::normalize(wanted > 0.0f ? toTarget : end - root);
    const glm::vec3 v = perpendicularTowards(u, pole - root, mid - root);
    // Law of cosines in the triangle root, mid, end: the root's angle between u and the first link.
    const float cosRoot = d > 0.0f ? std::clamp((l1 * l1 + d * d - l2 * l2) / (2.0f * l1 * d), -1.0f, 1.0f) : 1.0f;
    const float sinRoot = std::sqrt(std::max(0.0f, 1.0f - cosRoot * cosRoot));
    *newMid = root + l1 * (cosRoot * u + sinRoot * v);
    *newEnd = root + d * u;
    // Two rotations, as a skeleton applies them: the root turns the whole chain so that the
    // first link points at newMid (about the axis that also brings the plane of the chain
    // into the pole's plane), then the mid joint turns the second link onto newEnd.
    const glm::vec3 oldNormal = glm::cross(mid - root, end - mid);
    const glm::vec3 newNormal = glm::cross(*newMid - root, *newEnd - *newMid);
    glm::quat first = shortestArc(mid - root, *newMid - root);
    if (glm::dot(oldNormal, oldNormal) > 0.0f && glm::dot(newNormal, newNormal) > 0.0f) {
        // Twist about the new first link so that the old bend plane's normal lines up with the new one.
        const glm::vec3 link = glm::normalize(*newMid - root);
        const glm::vec3 turned = first * glm::normalize(oldNormal);
        const glm::vec3 a = turned - glm::dot(turned, link) * link, b = newNormal - glm::dot(newNormal, link) * link;
        if (glm::dot(a, a) > 1e-12f && glm::dot(b, b) > 1e-12f)
            first = glm::angleAxis(std::atan2(glm::dot(glm::cross(a, b), link), glm::dot(a, b)), link) * first;
    }
    *rootRotation = first;
    *midRotation = shortestArc(first * (end - mid), *newEnd - *newMid);
    return true;
}

bool FabrikJob::validate() const {
    if (chain.size() < 2 || output.size() != chain.size() || !allFinite(target) || !(tolerance >= 0.0f) || maxIterations < 1) return false;
    for (std::size_t i = 0; i < chain.size(); ++i) {
        if (!allFinite(chain[i])) return false;
        if (i > 0 && !(glm::length(chain[i] - chain[i - 1]) > 0.0f)) return false;
    }
    return true;
}

bool FabrikJob::run() const {
    if (!validate()) return false;
    const std::size_t n = chain.size();
    auto length = [this](std::size_t i) { return glm::length(chain[i + 1] - chain[i]); };
    // Direction from `from` to `to`, or the original chain's direction of link i if they meet.
    auto direction = [this](const glm::vec3& from, const glm::vec3& to, std::size_t i, bool forward) {
        const glm::vec3 d = to - from;
        const float l = glm::length(d);
        if (l > 0.0f) return d / l;
        return glm::normalize(forward ? chain[i + 1] - chain[i] : chain[i] - chain[i + 1]);
    };
    std::copy(chain.begin(), chain.end(), output.begin());
    float total = 0.0f;
    for (std::size_t i = 0; i + 1 < n; ++i) total += length(i);
    int passes = 0;
    if (glm::length(target - chain[0]) >= total) {
        for (std::size_t i = 0; i + 1 < n; ++i) output[i + 1] = output[i] + length(i) * direction(output[i], target, i, true);
    } else {
        while (passes < maxIterations && glm::length(output[n - 1] - target) > tolerance) {
            ++passes;
            output[n - 1] = target;
            for (std::size_t i = n - 1; i-- > 0;) output[i] = output[i + 1] + length(i) * direction(output[i + 1], output[i], i, false);
            output[0] = chain[0];
            for (std::size_t i = 0; i + 1 < n; ++i) output[i + 1] = output[i] + length(i) * direction(output[i], output[i + 1], i, true);
        }
    }
    if (iterations) *iterations = passes;
    if (reached) *reached = glm::length(output[n - 1] - target) <= tolerance;
    return true;
}

}  // namespace character
