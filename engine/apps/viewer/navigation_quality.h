#pragma once

// Navigation quality: an interactive view must keep up with the hand that moves it, so while
// the view moves, frames slower than a target time make the next ones smaller (a lower render
// resolution, shown stretched over the window); the first frame at rest is drawn at full
// quality again. A frame's time is taken to grow about as its pixel count, the square of the
// scale. Below full scale the frame also goes without MSAA and its level-of-detail shapes get
// the triangle budget scaled as the pixel count.

#include <engine_gl/scene_renderer.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace viewer {

class NavigationQuality {
public:
    static constexpr double kMinScale = 0.25;  // of the window's width and height

    // targetMs <= 0: always full quality.
    explicit NavigationQuality(double targetMs) : targetMs_(targetMs) {}

    // The scale of the next frame.
    double scale(bool moving) const { return moving ? movingScale_ : 1.0; }

    // After a moving frame that took frameMs milliseconds.
    void record(double frameMs) {
        if (targetMs_ <= 0.0 || !(frameMs >= 0.0)) return;
        if (frameMs > targetMs_) movingScale_ = std::max(kMinScale, movingScale_ * std::max(0.5, std::sqrt(targetMs_ / frameMs)));
        else if (frameMs < 0.5 * targetMs_) movingScale_ = std::min(1.0, movingScale_ * 1.15);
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
};

}  // namespace viewer
