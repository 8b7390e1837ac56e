#include "progressive.h"

namespace viewer {

ProgressiveView::ProgressiveView(const engine::Scene& scene, const engine::Registry& registry)
    : renderer_(scene, registry), worker_([this] { run(); }) {}

ProgressiveView::~ProgressiveView() {
    {
        std::lock_guard lock(mutex_);
        quit_ = true;
        cancel_ = true;
    }
    wake_.notify_all();
    worker_.join();
}

void ProgressiveView::start(ProgressiveJob job) {
    {
        std::lock_guard lock(mutex_);
        job_ = std::move(job);
        pending_ = true;
        cancel_ = true;
        samples_ = 0;
        fresh_ = false;
        error_.clear();
    }
    wake_.notify_all();
}

void ProgressiveView::stop() {
    std::unique_lock lock(mutex_);
    pending_ = false;
    cancel_ = true;
    idle_.wait(lock, [&] { return !busy_; });
}

bool ProgressiveView::takeImage(engine::Image& image, int& samples) {
    std::lock_guard lock(mutex_);
    if (!fresh_) return false;
    image = mean_;
    samples = samples_;
    fresh_ = false;
    return true;
}

int ProgressiveView::samples() const {
    std::lock_guard lock(mutex_);
    return samples_;
}

std::string ProgressiveView::error() const {
    std::lock_guard lock(mutex_);
    return error_;
}

void ProgressiveView::run() {
    std::unique_lock lock(mutex_);
    while (true) {
        wake_.wait(lock, [&] { return pending_ || quit_; });
        if (quit_) break;
        ProgressiveJob job = job_;
        pending_ = false;
        cancel_ = false;
        busy_ = true;
        lock.unlock();

        const int width = job.settings.width, height = job.settings.height;
        std::vector<double> sum(std::size_t(width) * std::size_t(height) * 3, 0.0);
        int done = 0;
        std::string failure;
        while (done < job.settings.samplesPerPixel && !cancel_.load()) {
            engine::RenderRequest request;
            request.settings = job.settings;
            request.settings.samplesPerPixel = 1;
            request.firstSample = done;
            request.time = job.time;
            request.camera = job.camera;
            request.worldFromCamera = job.worldFromCamera;
            request.cancel = &cancel_;
            engine::RenderResult result;
            try {
                result = renderer_.render(request);
            } catch (const std::exception& e) {
                failure = e.what();
                break;
            }
            if (result.cancelled) break;
            ++done;
            engine::Image mean(width, height, 3);
            mean.channelNames = {"R", "G", "B"};
            for (std::size_t i = 0; i < sum.size(); ++i) {
                sum[i] += double(result.color.pixels[i]);
                mean.pixels[i] = float(sum[i] / double(done));
            }
            std::lock_guard publish(mutex_);
            if (cancel_.load()) break;  // a newer view was asked for meanwhile
            mean_ = std::move(mean);
            samples_ = done;
            fresh_ = true;
        }

        lock.lock();
        if (!failure.empty()) error_ = failure;
        busy_ = false;
        idle_.notify_all();
    }
}

}  // namespace viewer
