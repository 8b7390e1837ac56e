#pragma once

// The viewer's offline view: the Embree renderer (engine::Renderer) rendering the current view
// on a worker thread in passes of one sample per pixel. Passes start at sample 0, 1, 2, ...
// (RenderRequest::firstSample), so their running mean is exactly the image one render with that
// many samples gives. A new view cancels the pass in flight and starts again from sample 0.
//
// While a job is active the worker evaluates the scene; callers must not evaluate it
// themselves until stop() returns.

#include <engine/image.h>
#include <engine/render.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace viewer {

struct ProgressiveJob {
    std::shared_ptr<const engine::Camera> camera;
    glm::mat4 worldFromCamera{1.0f};
    engine::RenderSettings settings;  // width, height and integrator; samplesPerPixel is the cap
    double time = 0.0;
};

class ProgressiveView {
public:
    ProgressiveView(const engine::Scene& scene, const engine::Registry& registry);
    ~ProgressiveView();
    ProgressiveView(const ProgressiveView&) = delete;
    ProgressiveView& operator=(const ProgressiveView&) = delete;

    // Starts accumulating for `job`, abandoning the previous one.
    void start(ProgressiveJob job);
    // Abandons the job and returns once the worker no longer touches the scene.
    void stop();

    // The mean of the passes done so far if a pass finished since the last call.
    bool takeImage(engine::Image& image, int& samples);
    int samples() const;
    // A renderer error (for the status line); empty if none.
    std::string error() const;

private:
    void run();

    engine::Renderer renderer_;
    mutable std::mutex mutex_;
    std::condition_variable wake_, idle_;
    ProgressiveJob job_;
    bool pending_ = false, quit_ = false, busy_ = false;
    std::atomic<bool> cancel_{false};
    engine::Image mean_;
    int samples_ = 0;
    bool fresh_ = false;
    std::string error_;
    std::thread worker_;
};

}  // namespace viewer
