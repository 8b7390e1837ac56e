#pragma once

// Navigation quality: an interactive view must keep up with the hand that moves it, so while
// the view moves, frames slower than a target time make the next ones smaller (a lower render
// resolution, shown stretched over the window); the first frame at rest is drawn at full
// quality again. A frame's time is taken to grow about as its pixel count, the square of the
// scale. Below full scale the frame also goes without MSAA and its level-of-detail shapes get
// the triangle budget scaled as the pixel count. A frame at rest may take longer, up to
// kRestFactor times the target; if one with MSAA takes longer still, the frames at rest go
// without MSAA from then on (multisampling multiplies a software rasterizer's cost), until
// MSAA is asked for again (resetRest()). And the full-quality frame waits until the view has
// rested kRestDelay, so that a pause in the middle of a gesture does not cost one.

#include <engine_gl/scene_renderer.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>

namespace viewer {

class NavigationQuality {
public:
    static constexpr double kMinScale = 0.25;  // of the window's width and height
    static constexpr double kRestFactor = 10.0;
    static constexpr std::chrono::milliseconds kRestDelay{300};

    // targetMs <= 0: always full quality.
    explicit NavigationQuality(double targetMs) : targetMs_(targetMs) {}

    // The scale of the next frame.
    double scale(bool moving) const { return moving ? movingScale_ : 1.0; }

    // The time of the last moving frame.
    void moved(std::chrono::steady_clock::time_point now) { lastMoved_ = now; }
    // How long a view at rest, last drawn at `lastScale`, waits before its full-quality frame
    // (zero: draw it now).
    std::chrono::steady_clock::duration restWait(std::chrono::steady_clock::time_point now, double lastScale) const {
        if (lastScale >= 1.0 || now - lastMoved_ >= kRestDelay) return std::chrono::steady_clock::duration::zero();
        return kRestDelay - (now - lastMoved_);
    }

    // After a moving frame that took frameMs milliseconds.
    void record(double frameMs) {
        if (targetMs_ <= 0.0 || !(frameMs >= 0.0)) return;
        if (frameMs > targetMs_) movingScale_ = std::max(kMinScale, movingScale_ * std::max(0.5, std::sqrt(targetMs_ / frameMs)));
        else if (frameMs < 0.5 * targetMs_) movingScale_ = std::min(1.0, movingScale_ * 1.15);
    }

    // After a frame at rest that took frameMs milliseconds with `samples` MSAA samples.
    void recordRest(double frameMs, int samples) {
        if (targetMs_ > 0.0 && samples > 1 && frameMs > kRestFactor * targetMs_) restWithoutMsaa_ = true;
    }
    void resetRest() { restWithoutMsaa_ = false; }
    bool restWithoutMsaa() const { return restWithoutMsaa_; }

    // The options of a frame at `scale` (at rest: scale 1).
    engine::gl::DrawOptions options(engine::gl::DrawOptions options, double scale) const {
        if (scale >= 1.0 && restWithoutMsaa_) options.samples = 1;
        return reduced(options, scale);
    }

    // The options of a frame drawn at `scale`.
    static engine::gl::DrawOptions reduced(engine::gl::DrawOptions options, double scale) {
        if (scale >= 1.0) return options;
        options.samples = 1;
        if (options.triangleBudget > 0)
            options.triangleBudget = std::max<std::size_t>(1, std::size_t(double(options.triangleBudget) * scale * scale));
        return options;
    }

private:
    double targetMs_;
    double movingScale_ = 1.0;
    bool restWithoutMsaa_ = false;
    std::chrono::steady_clock::time_point lastMoved_{};
};

}  // namespace viewer
