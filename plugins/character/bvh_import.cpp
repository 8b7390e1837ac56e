#include "bvh_import.h"

#include <engine/error.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string_view>

namespace character {

namespace {

// Splits the text into whitespace-separated tokens (CR counts as whitespace, so CRLF, LF and
// mixed files read alike), keeping each token's line.
class Tokens {
public:
    Tokens(std::string text, std::string file) : text_(std::move(text)), file_(std::move(file)) {}

    [[noreturn]] void fail(const std::string& message) const { failAt(line_, message); }
    [[noreturn]] void failAt(int line, const std::string& message) const {
        throw engine::Error(file_ + ":" + std::to_string(line) + ": " + message);
    }

    int line() const { return line_; }
    bool atEnd() {
        skipSpace();
        return position_ >= text_.size();
    }
    std::string_view next() {
        skipSpace();
        const std::size_t start = position_;
        while (position_ < text_.size() && !isSpace(text_[position_])) ++position_;
        if (start == position_) fail("unexpected end of file");
        return std::string_view(text_).substr(start, position_ - start);
    }
    void expect(std::string_view word) {
        const std::string_view token = next();
        if (token != word) fail("expected \"" + std::string(word) + "\", found \"" + std::string(token) + "\"");
    }
    float number() { return parseNumber(next(), line_); }
    float parseNumber(std::string_view token, int line) const {
        float value = 0.0f;
        // from_chars takes no leading '+'; BVH writers put none, but a lone '+' is harmless to allow.
        if (!token.empty() && token.front() == '+') token.remove_prefix(1);
        const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
        if (error != std::errc() || end != token.data() + token.size() || !std::isfinite(value))
            failAt(line, "\"" + std::string(token) + "\" is not a finite number");
        return value;
    }
    // The rest of the current line (for frame lines), advancing past its end.
    std::string_view restOfLine() {
        const std::size_t start = position_;
        while (position_ < text_.size() && text_[position_] != '\n') ++position_;
        const std::string_view line = std::string_view(text_).substr(start, position_ - start);
        if (position_ < text_.size()) {
            ++position_;
            ++line_;
        }
        return line;
    }

private:
    static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
    void skipSpace() {
        while (position_ < text_.size() && isSpace(text_[position_])) {
            if (text_[position_] == '\n') ++line_;
            ++position_;
        }
    }

    std::string text_;
    std::string file_;
    std::size_t position_ = 0;
    int line_ = 1;
};

class BvhParser {
public:
    explicit BvhParser(Tokens& tokens) : tokens_(tokens) {}

    BvhMotion run() {
        tokens_.expect("HIERARCHY");
        tokens_.expect("ROOT");
        parseJoint(-1, 0);
        if (tokens_.next() != "MOTION") tokens_.fail("expected \"MOTION\" after the hierarchy (one ROOT is supported)");
        tokens_.expect("Frames:");
        const float frames = tokens_.number();
        if (!(frames >= 1.0f && frames == std::floor(frames) && frames <= float(kMaxBvhValues)))
            tokens_.fail("the frame count must be a whole number from 1 to " + std::to_string(kMaxBvhValues));
        tokens_.expect("Frame");
        tokens_.expect("Time:");
        const float frameTime = tokens_.number();
        if (!(frameTime > 0.0f)) tokens_.fail("the frame time must be > 0");
        tokens_.restOfLine();
        const std::size_t frameCount = std::size_t(frames);
        if (channelCount_ == 0 || frameCount > kMaxBvhValues / channelCount_)
            tokens_.fail(std::to_string(frameCount) + " frames of " + std::to_string(channelCount_) + " channels: more than the " +
                         std::to_string(kMaxBvhValues) + " values supported, or no channels");
        motion_.frames = frameCount;
        motion_.frameTime = frameTime;
        motion_.values = readFrames(frameCount);
        return std::move(motion_);
    }

private:
    static constexpr int kMaxDepth = 256;

    // "OFFSET x y z": a joint's position in its parent's frame.
    glm::vec3 offset() {
        tokens_.expect("OFFSET");
        glm::vec3 value;
        for (int c = 0; c < 3; ++c) value[c] = tokens_.number();
        return value;
    }

    void parseJoint(int parent, int depth) {
        if (depth > kMaxDepth) tokens_.fail("joints nested deeper than " + std::to_string(kMaxDepth));
        const std::string name(tokens_.next());
        const int index = addJoint(name, parent);
        tokens_.expect("{");
        motion_.joints[std::size_t(index)].offset = offset();
        tokens_.expect("CHANNELS");
        const float count = tokens_.number();
        if (!(count >= 0.0f && count <= 6.0f && count == std::floor(count))) tokens_.fail("a joint has 0 to 6 channels");
        BvhJoint& joint = motion_.joints[std::size_t(index)];
        joint.firstValue = channelCount_;
        for (int c = 0; c < int(count); ++c) joint.channels.push_back(channel(tokens_.next()));
        channelCount_ += joint.channels.size();
        for (;;) {
            const std::string_view token = tokens_.next();
            if (token == "}") return;
            if (token == "JOINT") {
                parseJoint(index, depth + 1);
            } else if (token == "End") {
                tokens_.expect("Site");
                const int end = addJoint(name + " end", index);
                motion_.joints[std::size_t(end)].endSite = true;
                tokens_.expect("{");
                motion_.joints[std::size_t(end)].offset = offset();
                tokens_.expect("}");
            } else {
                tokens_.fail("expected \"JOINT\", \"End Site\" or \"}\", found \"" + std::string(token) + "\"");
            }
        }
    }

    int addJoint(const std::string& name, int parent) {
        motion_.joints.push_back({name, parent});
        return int(motion_.joints.size()) - 1;
    }

    BvhChannel channel(std::string_view token) const {
        static constexpr std::pair<std::string_view, BvhChannel> kNames[] = {
            {"Xposition", BvhChannel::Xposition}, {"Yposition", BvhChannel::Yposition}, {"Zposition", BvhChannel::Zposition},
            {"Xrotation", BvhChannel::Xrotation}, {"Yrotation", BvhChannel::Yrotation}, {"Zrotation", BvhChannel::Zrotation}};
        for (const auto& [name, value] : kNames)
            if (token == name) return value;
        tokens_.fail("unknown channel \"" + std::string(token) + "\"");
    }

    // Every frame's values, frame after frame; one line per frame.
    std::vector<float> readFrames(std::size_t frameCount) {
        std::vector<float> values;
        values.reserve(frameCount * channelCount_);
        std::size_t frame = 0;
        while (frame < frameCount) {
            if (tokens_.atEnd()) tokens_.fail("the file ends after " + std::to_string(frame) + " of " + std::to_string(frameCount) + " frames");
            const int line = tokens_.line();
            const std::string_view text = tokens_.restOfLine();
            std::size_t count = 0, position = 0;
            while (position < text.size()) {
                while (position < text.size() && (text[position] == ' ' || text[position] == '\t' || text[position] == '\r')) ++position;
                const std::size_t start = position;
                while (position < text.size() && text[position] != ' ' && text[position] != '\t' && text[position] != '\r') ++position;
                if (start == position) break;
                if (++count > channelCount_) break;
                values.push_back(tokens_.parseNumber(text.substr(start, position - start), line));
            }
            if (count == 0) continue;  // a blank line
            if (count != channelCount_)
                tokens_.failAt(line, "frame " + std::to_string(frame) + " has " +
                                         (count > channelCount_ ? "more than " + std::to_string(channelCount_) : std::to_string(count)) +
                                         " values, the hierarchy has " + std::to_string(channelCount_) + " channels");
            ++frame;
        }
        if (!tokens_.atEnd()) tokens_.fail("more frames than the " + std::to_string(frameCount) + " declared");
        return values;
    }

    Tokens& tokens_;
    BvhMotion motion_;
    std::size_t channelCount_ = 0;
};

}  // namespace

std::size_t BvhMotion::channelCount() const {
    std::size_t count = 0;
    for (const BvhJoint& joint : joints) count += joint.channels.size();
    return count;
}

BvhMotion readBvh(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw engine::Error(file.string() + ": cannot be read");
    std::ostringstream text;
    text << in.rdbuf();
    Tokens tokens(text.str(), file.string());
    return BvhParser(tokens).run();
}

CharacterAsset assetFromBvh(const BvhMotion& motion, float metresPerUnit, const std::string& clipName) {
    CharacterAsset asset;
    Skeleton& skeleton = asset.skeleton;
    for (const BvhJoint& joint : motion.joints) {
        skeleton.names.push_back(joint.name);
        skeleton.parents.push_back(joint.parent);
        skeleton.rest.push_back({joint.offset * metresPerUnit});
    }
    const std::size_t frameCount = motion.frames, channelCount = motion.channelCount();
    const std::vector<float>& values = motion.values;
    const double frameTime = motion.frameTime;
    Clip& clip = asset.clips.emplace_back();
    clip.name = clipName;
    clip.start = 0.0f;
    clip.end = float(double(frameCount - 1) * frameTime);
    for (std::size_t f = 0; f < frameCount; ++f) clip.times.push_back(float(double(f) * frameTime));
    const auto keys = std::uint32_t(frameCount);
    for (std::size_t j = 0; j < motion.joints.size(); ++j) {
        const BvhJoint& joint = motion.joints[j];
        bool hasPosition = false, hasRotation = false;
        for (BvhChannel c : joint.channels) (c <= BvhChannel::Zposition ? hasPosition : hasRotation) = true;
        if (hasPosition) {
            clip.channels.push_back({std::uint32_t(j), ChannelTarget::Translation, Interpolation::Linear, 0, keys, std::uint32_t(clip.values.size())});
            for (std::size_t f = 0; f < frameCount; ++f) {
                glm::vec3 t = skeleton.rest[j].translation;
                for (std::size_t c = 0; c < joint.channels.size(); ++c)
                    if (joint.channels[c] <= BvhChannel::Zposition) t[int(joint.channels[c])] += metresPerUnit * values[f * channelCount + joint.firstValue + c];
                clip.values.push_back(glm::vec4(t, 0.0f));
            }
        }
        if (hasRotation) {
            clip.channels.push_back({std::uint32_t(j), ChannelTarget::Rotation, Interpolation::Linear, 0, keys, std::uint32_t(clip.values.size())});
            for (std::size_t f = 0; f < frameCount; ++f) {
                // In the order listed: "Zrotation Yrotation Xrotation" is R = Rz Ry Rx.
                glm::quat q(1.0f, 0.0f, 0.0f, 0.0f);
                for (std::size_t c = 0; c < joint.channels.size(); ++c) {
                    if (joint.channels[c] <= BvhChannel::Zposition) continue;
                    glm::vec3 axis(0.0f);
                    axis[int(joint.channels[c]) - int(BvhChannel::Xrotation)] = 1.0f;
                    q = q * glm::angleAxis(engine::radians(values[f * channelCount + joint.firstValue + c]), axis);
                }
                q = glm::normalize(q);
                clip.values.push_back({q.x, q.y, q.z, q.w});
            }
        }
    }
    return asset;
}

CharacterAsset importBvh(const std::filesystem::path& file, float metresPerUnit) {
    return assetFromBvh(readBvh(file), metresPerUnit, file.stem().string());
}

}  // namespace character
