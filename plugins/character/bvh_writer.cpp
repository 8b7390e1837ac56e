#include "bvh_writer.h"

#include "animation_jobs.h"

#include <engine/atomic_file.h>
#include <engine/error.h>

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>

namespace character {

namespace {

constexpr double kDegrees = 180.0 / 3.14159265358979323846;

// (z, y, x) in degrees with R = Rz(z) Ry(y) Rx(x).
glm::dvec3 zyxAngles(const glm::quat& rotation) {
    const glm::dmat3 m = glm::mat3_cast(glm::dquat(rotation));  // m[column][row]
    const double sy = std::clamp(-m[0][2], -1.0, 1.0);
    const double y = std::asin(sy);
    double z, x;
    if (std::abs(sy) < 1.0 - 1e-12) {
        z = std::atan2(m[0][1], m[0][0]);
        x = std::atan2(m[1][2], m[2][2]);
    } else {
        // Gimbal lock (y = +-90 degrees): only z -+ x is defined; z = 0.
        z = 0.0;
        x = std::atan2(-m[2][1], m[1][1]);
    }
    return glm::dvec3(z, y, x) * kDegrees;
}

// The angle plus whole turns that lies nearest `previous`.
double nearestTurn(double angle, double previous) { return angle - 360.0 * std::round((angle - previous) / 360.0); }

void appendNumber(std::string& text, float value) {
    std::array<char, 32> buffer;
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value == 0.0f ? 0.0f : value);  // no "-0"
    text.append(buffer.data(), result.ptr);
}

std::string bvhName(std::string name) {
    for (char& c : name)
        if (c == ' ' || c == '\t' || c == '\r' || c == '\n') c = '_';
    return name.empty() ? "joint" : name;
}

}  // namespace

BvhMotion bvhFromClip(const Skeleton& skeleton, const Clip& clip, float frameTime, float metresPerUnit) {
    const std::size_t n = skeleton.size();
    if (!(frameTime > 0.0f) || !(metresPerUnit > 0.0f)) throw engine::Error("BVH output needs a frame time and a unit > 0");
    std::vector<std::vector<std::size_t>> children(n);
    std::vector<std::size_t> roots;
    for (std::size_t j = 0; j < n; ++j) (skeleton.parents[j] < 0 ? roots : children[std::size_t(skeleton.parents[j])]).push_back(j);
    if (roots.size() != 1) throw engine::Error("a BVH file has one root joint; the skeleton has " + std::to_string(roots.size()));

    std::vector<bool> translated(n, false), rotated(n, false);
    for (const Channel& channel : clip.channels) {
        if (channel.joint >= n) throw engine::Error("the clip animates joint " + std::to_string(channel.joint) + " of " + std::to_string(n));
        if (channel.target == ChannelTarget::Translation) translated[channel.joint] = true;
        if (channel.target == ChannelTarget::Rotation) rotated[channel.joint] = true;
    }
    const float duration = std::max(0.0f, clip.duration());
    // A last frame within a ten-thousandth of a frame after the end counts as at the end.
    const double frameCount = std::floor(double(duration) / double(frameTime) + 1e-4) + 1.0;

    // Joints in a depth-first pass (file order), with an End Site under each leaf that needs one.
    BvhMotion motion;
    motion.frameTime = frameTime;
    std::vector<int> jointOf;  // skeleton joint of each BVH joint, -1 for an added End Site
    std::vector<std::pair<std::size_t, int>> stack{{roots.front(), -1}};
    while (!stack.empty()) {
        const auto [j, parent] = stack.back();
        stack.pop_back();
        const JointTransform& rest = skeleton.rest[j];
        if (glm::any(glm::greaterThan(glm::abs(rest.scale - glm::vec3(1.0f)), glm::vec3(1e-5f))))
            throw engine::Error("joint \"" + skeleton.names[j] + "\" scales: BVH holds no scale");
        const bool leaf = children[j].empty();
        const bool restRotated = std::abs(std::abs(rest.rotation.w) - 1.0f) > 1e-7f;
        BvhJoint joint{skeleton.names[j], parent, rest.translation / metresPerUnit};
        joint.endSite = leaf && parent >= 0 && !translated[j] && !rotated[j] && !restRotated;
        if (!joint.endSite) {
            if (parent < 0 || translated[j]) joint.channels = {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition};
            joint.channels.insert(joint.channels.end(), {BvhChannel::Zrotation, BvhChannel::Yrotation, BvhChannel::Xrotation});
        }
        const int index = int(motion.joints.size());
        motion.joints.push_back(std::move(joint));
        jointOf.push_back(int(j));
        if (leaf && !motion.joints.back().endSite) {
            motion.joints.push_back({skeleton.names[j] + " end", index, glm::vec3(0.0f), {}, true});
            jointOf.push_back(-1);
        }
        for (auto child = children[j].rbegin(); child != children[j].rend(); ++child) stack.push_back({*child, index});
    }
    std::size_t channels = 0;
    for (BvhJoint& joint : motion.joints) {
        joint.firstValue = channels;
        channels += joint.channels.size();
    }
    if (frameCount * double(std::max<std::size_t>(channels, 1)) > double(kMaxBvhValues))
        throw engine::Error(std::to_string(std::size_t(frameCount)) + " frames of " + std::to_string(channels) + " channels: more than the " +
                            std::to_string(kMaxBvhValues) + " values a BVH file may hold");
    motion.frames = std::size_t(frameCount);
    motion.values.resize(motion.frames * channels);

    std::vector<JointTransform> pose(n);
    for (std::size_t f = 0; f < motion.frames; ++f) {
        const float time = std::min(clip.end, float(double(clip.start) + double(f) * double(frameTime)));
        if (!SamplingJob{&clip, time, skeleton.rest, pose}.run()) throw engine::Error("the clip does not fit the skeleton");
        for (std::size_t b = 0; b < motion.joints.size(); ++b) {
            const BvhJoint& joint = motion.joints[b];
            if (joint.channels.empty()) continue;
            const JointTransform& local = pose[std::size_t(jointOf[b])];
            if (glm::any(glm::greaterThan(glm::abs(local.scale - glm::vec3(1.0f)), glm::vec3(1e-5f))))
                throw engine::Error("joint \"" + joint.name + "\" scales at " + std::to_string(time) + " s: BVH holds no scale");
            float* values = &motion.values[f * channels + joint.firstValue];
            std::size_t c = 0;
            if (joint.channels.size() == 6)
                for (; c < 3; ++c) values[c] = (local.translation[int(c)] - joint.offset[int(c)] * metresPerUnit) / metresPerUnit;
            const glm::dvec3 angles = zyxAngles(local.rotation);
            for (int a = 0; a < 3; ++a, ++c)
                values[c] = float(f > 0 ? nearestTurn(angles[a], double(motion.values[(f - 1) * channels + joint.firstValue + c])) : angles[a]);
        }
    }
    return motion;
}

std::string formatBvh(const BvhMotion& motion) {
    std::string text = "HIERARCHY\n";
    auto offset = [&](const BvhJoint& joint, const std::string& indent) {
        text += indent + "OFFSET ";
        for (int c = 0; c < 3; ++c) {
            if (c) text += ' ';
            appendNumber(text, joint.offset[c]);
        }
        text += '\n';
    };
    static constexpr const char* kChannelNames[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
    // Each joint's block closes when the next joint is not below it.
    std::vector<std::size_t> open;
    auto closeTo = [&](int parent) {
        while (!open.empty() && int(open.back()) != parent) {
            open.pop_back();
            text += std::string(open.size(), '\t') + "}\n";
        }
    };
    for (std::size_t j = 0; j < motion.joints.size(); ++j) {
        const BvhJoint& joint = motion.joints[j];
        closeTo(joint.parent);
        const std::string indent(open.size(), '\t');
        if (joint.endSite) {
            text += indent + "End Site\n" + indent + "{\n";
            offset(joint, indent + "\t");
            text += indent + "}\n";
            continue;
        }
        text += indent + (joint.parent < 0 ? "ROOT " : "JOINT ") + bvhName(joint.name) + "\n" + indent + "{\n";
        offset(joint, indent + "\t");
        text += indent + "\tCHANNELS " + std::to_string(joint.channels.size());
        for (BvhChannel channel : joint.channels) text += std::string(" ") + kChannelNames[int(channel)];
        text += '\n';
        open.push_back(j);
    }
    closeTo(-1);
    text += "MOTION\nFrames: " + std::to_string(motion.frames) + "\nFrame Time: ";
    appendNumber(text, motion.frameTime);
    text += '\n';
    const std::size_t channels = motion.channelCount();
    for (std::size_t f = 0; f < motion.frames; ++f) {
        for (std::size_t c = 0; c < channels; ++c) {
            if (c) text += ' ';
            appendNumber(text, motion.values[f * channels + c]);
        }
        text += '\n';
    }
    return text;
}

void writeBvh(const std::filesystem::path& file, const BvhMotion& motion) {
    const std::string text = formatBvh(motion);
    engine::writeAtomically(file, [&](const std::filesystem::path& temporary) {
        std::ofstream out(temporary, std::ios::binary);
        out.write(text.data(), std::streamsize(text.size()));
        out.close();
        if (!out) throw engine::Error(file.string() + ": cannot write the BVH file");
    });
}

}  // namespace character
