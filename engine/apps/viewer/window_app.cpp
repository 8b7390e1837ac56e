#include "window_app.h"

#include "camera_controller.h"
#include "navigation_quality.h"
#include "progressive.h"

#include <engine/image.h>
#include <engine_gl/gl.h>
#include <engine_gl/overlay.h>
#include <engine_gl/scene_renderer.h>
#include <engine_gl/shader.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

namespace viewer {

namespace {

// The last message GLFW reported, for errors that name why a window could not be made.
std::string glfwMessage;
extern "C" void onGlfwError(int, const char* description) { glfwMessage = description ? description : ""; }

// Samples the offline view accumulates before it rests.
constexpr int kMaxOfflineSamples = 1024;
constexpr int kTimelineHeight = 22;  // window pixels, at the bottom, for animated scenes
// The range of the level-of-detail keys.
constexpr float kMinPixelError = 0.125f, kMaxPixelError = 256.0f;

struct GlfwSession {
    GlfwSession() {
        glfwSetErrorCallback(onGlfwError);
        if (!glfwInit())
            throw engine::Error("no display to open a window on (" + (glfwMessage.empty() ? std::string("GLFW could not start") : glfwMessage) +
                                "); draw without one with --headless -o OUT.png, or run the viewer under xvfb-run");
    }
    ~GlfwSession() { glfwTerminate(); }
    GlfwSession(const GlfwSession&) = delete;
    GlfwSession& operator=(const GlfwSession&) = delete;
};

std::string withThousands(std::size_t n) {
    std::string digits = std::to_string(n), result;
    for (std::size_t i = 0; i < digits.size(); ++i) {
        if (i > 0 && (digits.size() - i) % 3 == 0) result += ',';
        result += digits[i];
    }
    return result;
}

// Without trailing zeros: 0.5, 2, 0.125.
std::string formatShort(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", value);
    return text;
}

std::string formatFixed(double value, int decimals) {
    char text[32];
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
    return text;
}

const char* const kHelp[] = {
    "MOUSE",
    "  LEFT DRAG        ORBIT (FLY MODE: LOOK AROUND)",
    "  MIDDLE / SHIFT+LEFT DRAG   PAN",
    "  RIGHT DRAG, WHEEL          DOLLY",
    "  TIMELINE BAR     SCRUB",
    "KEYS",
    "  W A S D / Q E    FLY FORWARD LEFT BACK RIGHT / DOWN UP (SHIFT: FASTER)",
    "  TAB              ORBIT / FLY MODE",
    "  F                FRAME THE SCENE",
    "  C, SHIFT+C, 1-9  NEXT, PREVIOUS, N-TH SCENE CAMERA; 0: BACK TO IT",
    "  SPACE            PLAY / PAUSE",
    "  LEFT / RIGHT     STEP ONE FRAME; HOME / END: FIRST / LAST",
    "  Z N B L K        WIREFRAME, NORMALS, BOUNDS, LIGHTS, SKELETONS",
    "  H                SHADOWS;  M: MSAA ON / OFF;  T: RAY-CAST / TESSELLATED SPHERES",
    "  [ / ]            FINER / COARSER LEVEL OF DETAIL (HALF, TWICE THE PIXEL ERROR)",
    "  R                OFFLINE (EMBREE) VIEW, PROGRESSIVE",
    "  P, SHIFT+P       SCREENSHOT OF THE SCENE, OF THE WHOLE WINDOW",
    "  F1               THIS HELP;  ESC: QUIT",
};

class App {
public:
    App(const Options& options, const engine::Scene& scene, const engine::Registry& registry, GLFWwindow* window)
        : options_(options), scene_(scene), registry_(registry), window_(window),
          shaderFolder_(options.shaderDir.value_or(engine::gl::defaultShaderFolder())), renderer_(shaderFolder_),
          overlay_(shaderFolder_), controller_(registry) {
        drawOptions_.samples = options.samples;
        drawOptions_.shadows = options.shadows;
        drawOptions_.raycast = options.raycast;
        drawOptions_.raycastCostly = options.raycastCostly;
        drawOptions_.skeletons = options.skeletons;
        drawOptions_.gpuSkinning = options.gpuSkinning;
        drawOptions_.pixelError = options.pixelError;
        drawOptions_.triangleBudget = std::size_t(options.triangleBudget);
        frame_ = scene.settings.frameStart;
        const std::string wanted = options.camera.value_or(scene.settings.camera);
        for (std::size_t i = 0; i < scene.cameras.size(); ++i)
            if (scene.cameras[i].name == wanted) cameraIndex_ = int(i);
        glfwSetWindowUserPointer(window, this);
        glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int mods) {
            static_cast<App*>(glfwGetWindowUserPointer(w))->onKey(key, action, mods);
        });
        glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int button, int action, int mods) {
            static_cast<App*>(glfwGetWindowUserPointer(w))->onMouseButton(button, action, mods);
        });
        glfwSetCursorPosCallback(window, [](GLFWwindow* w, double x, double y) {
            static_cast<App*>(glfwGetWindowUserPointer(w))->onCursor(x, y);
        });
        glfwSetScrollCallback(window, [](GLFWwindow* w, double, double y) {
            static_cast<App*>(glfwGetWindowUserPointer(w))->onScroll(y);
        });
        evaluate(true);
        drawnRevision_ = controller_.revision();
    }

    ~App() {
        if (offline_) offline_->stop();
    }

    int loop() {
        if (options_.offline) toggleOffline();
        int framesDrawn = 0;
        auto last = std::chrono::steady_clock::now();
        while (!glfwWindowShouldClose(window_)) {
            // Idle windows wait for input; animation, flying and the offline view keep going.
            if (options_.exitAfter || playing_ || offlineActive_ || flyKeysHeld()) {
                glfwPollEvents();
            } else {
                // A view that stopped moving wakes for its full-quality frame.
                const double restWait = std::chrono::duration<double>(quality_.restWait(std::chrono::steady_clock::now(), drawnScale_)).count();
                glfwWaitEventsTimeout(restWait > 0.0 ? std::min(restWait, 0.25) : 0.25);
            }
            const auto now = std::chrono::steady_clock::now();
            const double dt = std::min(std::chrono::duration<double>(now - last).count(), 0.25);
            last = now;
            update(dt);
            drawFrame();
            ++framesDrawn;
            const bool last = options_.exitAfter && framesDrawn >= *options_.exitAfter;
            // Before the swap: the window's image is then still in the back buffer.
            if (last && options_.screenshot) saveScreenshot(*options_.screenshot, options_.screenshotWindow);
            if (windowShotRequested_) {
                windowShotRequested_ = false;
                saveNumberedScreenshot(true);
            }
            glfwSwapBuffers(window_);
            if (last) break;
        }
        return 0;
    }

private:
    // -------------------------------------------------------------------------------------
    // Scene state

    double time() const { return scene_.frameTime(int(std::floor(frame_))); }
    bool animated() const { return scene_.isAnimated() && scene_.settings.frameEnd > scene_.settings.frameStart; }

    // Evaluates the scene at the current frame and camera (never while the offline view owns
    // the scene). `resetView` puts the interactive camera back onto the scene camera.
    void evaluate(bool resetView) {
        const std::string& cameraName = scene_.cameras.empty() ? std::string() : scene_.cameras[std::size_t(cameraIndex_)].name;
        evaluated_ = scene_.evaluate(time(), cameraName);
        evaluatedFrame_ = int(std::floor(frame_));
        // A scene camera that follows an animated node keeps following it until the user moves.
        if (resetView || !controller_.detached())
            controller_.reset(scene_.cameras[std::size_t(cameraIndex_)].camera, evaluated_.worldFromCamera, aspect(),
                              evaluated_.bounds);
    }

    float aspect() const {
        int width = 1, height = 1;
        glfwGetFramebufferSize(window_, &width, &height);
        return float(std::max(width, 1)) / float(std::max(height, 1));
    }

    bool flyKeysHeld() const {
        for (int key : {GLFW_KEY_W, GLFW_KEY_A, GLFW_KEY_S, GLFW_KEY_D, GLFW_KEY_Q, GLFW_KEY_E})
            if (glfwGetKey(window_, key) == GLFW_PRESS) return true;
        return false;
    }

    void update(double dt) {
        glm::vec3 move(0.0f);
        if (glfwGetKey(window_, GLFW_KEY_D) == GLFW_PRESS) move.x += 1.0f;
        if (glfwGetKey(window_, GLFW_KEY_A) == GLFW_PRESS) move.x -= 1.0f;
        if (glfwGetKey(window_, GLFW_KEY_E) == GLFW_PRESS) move.y += 1.0f;
        if (glfwGetKey(window_, GLFW_KEY_Q) == GLFW_PRESS) move.y -= 1.0f;
        if (glfwGetKey(window_, GLFW_KEY_W) == GLFW_PRESS) move.z += 1.0f;
        if (glfwGetKey(window_, GLFW_KEY_S) == GLFW_PRESS) move.z -= 1.0f;
        if (move != glm::vec3(0.0f)) {
            const bool fast = glfwGetKey(window_, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS || glfwGetKey(window_, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
            controller_.fly(move * float(dt) * 0.4f * controller_.sceneScale() * (fast ? 4.0f : 1.0f));
        }
        if (playing_) {
            frame_ += dt * scene_.settings.framesPerSecond;
            const double span = double(scene_.settings.frameEnd - scene_.settings.frameStart + 1);
            if (frame_ >= double(scene_.settings.frameEnd) + 1.0) frame_ -= span;
        }
        const bool frameChanged = int(std::floor(frame_)) != evaluatedFrame_;
        if (frameChanged && !offlineActive_) evaluate(false);
        if (offlineActive_) {
            int width = 1, height = 1;
            glfwGetFramebufferSize(window_, &width, &height);
            if (controller_.revision() != jobRevision_ || int(std::floor(frame_)) != jobFrame_ || width != jobWidth_ ||
                height != jobHeight_)
                startOfflineJob();
        }
    }

    // -------------------------------------------------------------------------------------
    // Drawing

    void drawFrame() {
        int width = 1, height = 1;
        glfwGetFramebufferSize(window_, &width, &height);
        width = std::max(width, 1), height = std::max(height, 1);
        const auto start = std::chrono::steady_clock::now();
        bool drawn = true;
        if (offlineActive_) {
            engine::Image image;
            int samples = 0;
            if (offline_->takeImage(image, samples)) offlineImage_ = std::move(image);
            if (offlineImage_.width > 0) {
                renderer_.presentImage(offlineImage_, width, height);
            } else {
                // Until the first pass lands, the OpenGL image of the scene as last evaluated
                // (drawing it evaluates nothing: the worker owns the scene now).
                drawn = drawOpenGl(width, height);
            }
        } else {
            drawn = drawOpenGl(width, height);
        }
        // The frame time is that of frames drawn, not of the last one shown again.
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        if (drawn) frameMs_ = frameMs_ <= 0.0 ? ms : 0.9 * frameMs_ + 0.1 * ms;
        drawOverlay(width, height);
    }

    // While the view moves, the frame may be smaller (NavigationQuality). False: the last
    // frame was shown again, the view has not rested long enough for its full-quality one.
    bool drawOpenGl(int width, int height) {
        const bool moving = controller_.revision() != drawnRevision_ || drag_ != Drag::None || flyKeysHeld() || playing_;
        const auto now = std::chrono::steady_clock::now();
        if (!moving && quality_.restWait(now, drawnScale_) > std::chrono::steady_clock::duration::zero()) {
            renderer_.present(width, height);
            return false;
        }
        if (moving) quality_.moved(now);
        drawnRevision_ = controller_.revision();
        drawnScale_ = quality_.scale(moving);
        const std::shared_ptr<const engine::Camera> camera = controller_.camera();
        const engine::gl::View view{camera.get(), controller_.worldFromCamera(), std::max(1, int(std::lround(width * drawnScale_))),
                                    std::max(1, int(std::lround(height * drawnScale_)))};
        const engine::gl::DrawOptions options = quality_.options(drawOptions_, drawnScale_);
        drawnSamples_ = options.samples;
        const auto start = std::chrono::steady_clock::now();
        renderer_.draw(evaluated_, view, options);
        if (renderer_.stats().lightsLeftOut > 0 && !lightsWarned_) {
            lightsWarned_ = true;
            showMessage("the OpenGL view is lit by the first " + std::to_string(engine::gl::kMaxDrawnLights) + " lights; " +
                        std::to_string(renderer_.stats().lightsLeftOut) + " more are left out");
        }
        renderer_.present(width, height);
        glFinish();  // so that the frame time measures the drawing, not the queueing
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        if (moving) {
            quality_.record(ms);
        } else {
            const bool hadMsaa = !quality_.restWithoutMsaa();
            quality_.recordRest(ms, options.samples);
            if (hadMsaa && quality_.restWithoutMsaa()) showMessage("frames at rest are slow: MSAA is off (M turns it on again)");
        }
        return true;
    }

    void scalePixelError(float factor) {
        drawOptions_.pixelError = std::clamp(drawOptions_.pixelError * factor, kMinPixelError, kMaxPixelError);
        showMessage("level of detail: " + formatShort(drawOptions_.pixelError) + " pixels of error");
    }

    void drawOverlay(int width, int height) {
        const int line = overlay_.lineHeight(), pad = 6;
        std::string status = formatFixed(frameMs_, 1) + " MS  " + withThousands(renderer_.stats().triangles) + " TRIS  CAM " +
                             (scene_.cameras.empty() ? std::string("-") : scene_.cameras[std::size_t(cameraIndex_)].name) +
                             (controller_.detached() ? "*" : "") + "  " +
                             (controller_.mode == NavigationMode::Orbit ? "ORBIT" : "FLY");
        if (animated() || scene_.settings.frameEnd != scene_.settings.frameStart)
            status += "  FRAME " + std::to_string(int(std::floor(frame_))) + " [" + std::to_string(scene_.settings.frameStart) +
                      "-" + std::to_string(scene_.settings.frameEnd) + "] " + (playing_ ? "PLAY" : "PAUSE");
        if (offlineActive_) {
            status += "  OFFLINE " + scene_.settings.integrator.type + " " + std::to_string(offline_->samples()) + " SPP";
            const std::string error = offline_->error();
            if (!error.empty()) status += "  ERROR: " + error;
        }
        std::string flags;
        if (drawOptions_.wireframe) flags += " WIRE";
        if (drawOptions_.normals) flags += " NORMALS";
        if (drawOptions_.bounds) flags += " BOUNDS";
        if (drawOptions_.skeletons) flags += " SKELETON";
        if (drawOptions_.lights) flags += " LIGHTS";
        if (!drawOptions_.shadows) flags += " NOSHADOW";
        if (drawnSamples_ <= 1) flags += " NOMSAA";
        if (!drawOptions_.raycast) flags += " TESSELLATED";
        if (renderer_.stats().residentPieces > 0) flags += " LOD " + formatShort(drawOptions_.pixelError) + "PX";
        if (drawnScale_ < 1.0) flags += " SCALE " + std::to_string(int(std::lround(100.0 * drawnScale_))) + "%";
        status += flags + "   F1: HELP";
        overlay_.panel(0, 0, width, line + 2 * pad, glm::vec4(0.0f, 0.0f, 0.0f, 0.55f));
        overlay_.text(pad, pad, status);
        int y = line + 3 * pad;
        if (!message_.empty() && std::chrono::steady_clock::now() < messageUntil_) {
            overlay_.panel(0, y - pad, overlay_.textWidth(message_) + 2 * pad, line + 2 * pad, glm::vec4(0.0f, 0.0f, 0.0f, 0.55f));
            overlay_.text(pad, y, message_, glm::vec4(1.0f, 0.9f, 0.4f, 1.0f));
            y += line + 2 * pad;
        }
        if (showHelp_) {
            int helpWidth = 0;
            for (const char* text : kHelp) helpWidth = std::max(helpWidth, overlay_.textWidth(text));
            const int count = int(sizeof kHelp / sizeof kHelp[0]);
            overlay_.panel(0, y - pad, helpWidth + 2 * pad, count * line + 2 * pad, glm::vec4(0.0f, 0.0f, 0.0f, 0.7f));
            for (int i = 0; i < count; ++i) overlay_.text(pad, y + i * line, kHelp[i]);
        }
        if (animated()) {
            // The timeline: the whole frame range across the window, the current frame marked.
            const int top = height - kTimelineHeight;
            overlay_.panel(0, top, width, kTimelineHeight, glm::vec4(0.0f, 0.0f, 0.0f, 0.55f));
            const double span = double(scene_.settings.frameEnd - scene_.settings.frameStart + 1);
            const int x = int((std::floor(frame_) - scene_.settings.frameStart + 0.5) / span * width);
            overlay_.panel(0, top + kTimelineHeight / 2 - 1, width, 2, glm::vec4(0.6f, 0.6f, 0.6f, 0.8f));
            overlay_.panel(x - 2, top + 3, 5, kTimelineHeight - 6, glm::vec4(1.0f, 0.8f, 0.2f, 1.0f));
        }
        overlay_.flush(width, height);
    }

    void showMessage(const std::string& text) {
        message_ = text;
        messageUntil_ = std::chrono::steady_clock::now() + std::chrono::seconds(3);
        if (!options_.quiet) std::cerr << "viewer: " << text << "\n";
    }

    // The scene as shown without the overlay (the OpenGL image, or the offline one), or the
    // whole window as it is on screen, status line included.
    void saveScreenshot(const std::filesystem::path& path, bool wholeWindow) {
        if (wholeWindow) {
            int width = 1, height = 1;
            glfwGetFramebufferSize(window_, &width, &height);
            std::vector<unsigned char> pixels(std::size_t(width) * std::size_t(height) * 4);
            glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
            glReadBuffer(GL_BACK);
            glPixelStorei(GL_PACK_ALIGNMENT, 1);
            glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, pixels.data());
            engine::gl::checkErrors("reading the window");
            engine::Image image(width, height, 3);
            image.channelNames = {"R", "G", "B"};
            for (int y = 0; y < height; ++y)
                for (int x = 0; x < width; ++x)
                    for (int c = 0; c < 3; ++c)
                        image.at(x, y)[c] = float(pixels[(std::size_t(height - 1 - y) * std::size_t(width) + std::size_t(x)) * 4 + std::size_t(c)]) / 255.0f;
            // The window holds sRGB-encoded values already.
            engine::writeImage(path, image, {engine::PixelFormat::UInt8, false});
        } else {
            const engine::Image image = offlineActive_ && offlineImage_.width > 0 ? offlineImage_ : renderer_.readColor();
            engine::writeImage(path, image);
        }
        showMessage("saved " + path.string());
    }

    void saveNumberedScreenshot(bool wholeWindow) {
        char name[32];
        std::snprintf(name, sizeof name, "viewer-%04d.png", ++screenshotCount_);
        try {
            saveScreenshot(options_.screenshot.value_or(name), wholeWindow);
        } catch (const std::exception& e) {
            showMessage(std::string("screenshot failed: ") + e.what());
        }
    }

    // -------------------------------------------------------------------------------------
    // The offline view

    void toggleOffline() {
        if (offlineActive_) {
            offline_->stop();
            offlineActive_ = false;
            offlineImage_ = {};
            if (int(std::floor(frame_)) != evaluatedFrame_) evaluate(false);
            return;
        }
        if (!offline_) offline_ = std::make_unique<ProgressiveView>(scene_, registry_);
        offlineActive_ = true;
        startOfflineJob();
    }

    void startOfflineJob() {
        int width = 1, height = 1;
        glfwGetFramebufferSize(window_, &width, &height);
        ProgressiveJob job;
        job.camera = controller_.camera();
        job.worldFromCamera = controller_.worldFromCamera();
        job.settings = scene_.settings;
        job.settings.camera = scene_.cameras[std::size_t(cameraIndex_)].name;
        job.settings.width = std::max(width, 1);
        job.settings.height = std::max(height, 1);
        job.settings.samplesPerPixel = kMaxOfflineSamples;
        job.time = time();
        // The scene camera of an animated node must be placed at the job's time.
        if (!controller_.detached()) {
            job.camera = nullptr;  // the renderer then uses the scene camera at job.time
        }
        offline_->start(std::move(job));
        offlineImage_ = {};
        jobRevision_ = controller_.revision();
        jobFrame_ = int(std::floor(frame_));
        jobWidth_ = width, jobHeight_ = height;
    }

    // -------------------------------------------------------------------------------------
    // Input

    void setFrame(double frame) {
        frame_ = std::clamp(frame, double(scene_.settings.frameStart), double(scene_.settings.frameEnd));
    }

    void switchCamera(int index) {
        if (scene_.cameras.empty()) return;
        const int count = int(scene_.cameras.size());
        cameraIndex_ = ((index % count) + count) % count;
        if (offlineActive_) {
            // The controller takes the camera without evaluating the scene: the worker owns it.
            offline_->stop();
            evaluate(true);
            startOfflineJob();
        } else {
            evaluate(true);
        }
        showMessage("camera " + scene_.cameras[std::size_t(cameraIndex_)].name);
    }

    void onKey(int key, int action, int mods) {
        if (action != GLFW_PRESS && !(action == GLFW_REPEAT && (key == GLFW_KEY_LEFT || key == GLFW_KEY_RIGHT))) return;
        const bool shift = (mods & GLFW_MOD_SHIFT) != 0;
        switch (key) {
            case GLFW_KEY_ESCAPE: glfwSetWindowShouldClose(window_, GLFW_TRUE); break;
            case GLFW_KEY_TAB:
                controller_.mode = controller_.mode == NavigationMode::Orbit ? NavigationMode::Fly : NavigationMode::Orbit;
                break;
            case GLFW_KEY_F: controller_.frame(evaluated_.bounds); break;
            case GLFW_KEY_C: switchCamera(cameraIndex_ + (shift ? -1 : 1)); break;
            case GLFW_KEY_0: switchCamera(cameraIndex_); break;
            case GLFW_KEY_SPACE: playing_ = !playing_ && animated(); break;
            case GLFW_KEY_LEFT: playing_ = false, setFrame(std::floor(frame_) - 1.0); break;
            case GLFW_KEY_RIGHT: playing_ = false, setFrame(std::floor(frame_) + 1.0); break;
            case GLFW_KEY_HOME: playing_ = false, setFrame(scene_.settings.frameStart); break;
            case GLFW_KEY_END: playing_ = false, setFrame(scene_.settings.frameEnd); break;
            case GLFW_KEY_Z: drawOptions_.wireframe = !drawOptions_.wireframe; break;
            case GLFW_KEY_N: drawOptions_.normals = !drawOptions_.normals; break;
            case GLFW_KEY_B: drawOptions_.bounds = !drawOptions_.bounds; break;
            case GLFW_KEY_K: drawOptions_.skeletons = !drawOptions_.skeletons; break;
            case GLFW_KEY_L: drawOptions_.lights = !drawOptions_.lights; break;
            case GLFW_KEY_H: drawOptions_.shadows = !drawOptions_.shadows; break;
            case GLFW_KEY_T: drawOptions_.raycast = !drawOptions_.raycast; break;
            case GLFW_KEY_M:
                // MSAA as frames at rest have it, toggled; on again also where navigation quality turned it off.
                if (drawOptions_.samples > 1 && !quality_.restWithoutMsaa()) {
                    drawOptions_.samples = 1;
                } else {
                    drawOptions_.samples = std::max(options_.samples, 4);
                    quality_.resetRest();
                }
                break;
            case GLFW_KEY_R: toggleOffline(); break;
            case GLFW_KEY_LEFT_BRACKET: scalePixelError(0.5f); break;
            case GLFW_KEY_RIGHT_BRACKET: scalePixelError(2.0f); break;
            case GLFW_KEY_P:
                // The whole window must be read before the next swap; the scene image any time.
                if (shift) windowShotRequested_ = true;
                else saveNumberedScreenshot(false);
                break;
            case GLFW_KEY_F1: showHelp_ = !showHelp_; break;
            default:
                if (key >= GLFW_KEY_1 && key <= GLFW_KEY_9 && key - GLFW_KEY_1 < int(scene_.cameras.size()))
                    switchCamera(key - GLFW_KEY_1);
        }
    }

    bool inTimeline(double y) const {
        int windowWidth = 1, windowHeight = 1;
        glfwGetWindowSize(window_, &windowWidth, &windowHeight);
        return animated() && y >= windowHeight - kTimelineHeight;
    }

    void scrubTo(double x) {
        int windowWidth = 1, windowHeight = 1;
        glfwGetWindowSize(window_, &windowWidth, &windowHeight);
        const double span = double(scene_.settings.frameEnd - scene_.settings.frameStart + 1);
        playing_ = false;
        setFrame(std::floor(scene_.settings.frameStart + std::clamp(x / std::max(windowWidth, 1), 0.0, 0.9999) * span));
    }

    void onMouseButton(int button, int action, int mods) {
        double x = 0.0, y = 0.0;
        glfwGetCursorPos(window_, &x, &y);
        lastCursor_ = {x, y};
        if (action == GLFW_RELEASE) {
            drag_ = Drag::None;
            return;
        }
        if (button == GLFW_MOUSE_BUTTON_LEFT && inTimeline(y)) {
            drag_ = Drag::Scrub;
            scrubTo(x);
        } else if (button == GLFW_MOUSE_BUTTON_MIDDLE || (button == GLFW_MOUSE_BUTTON_LEFT && (mods & GLFW_MOD_SHIFT))) {
            drag_ = Drag::Pan;
        } else if (button == GLFW_MOUSE_BUTTON_LEFT) {
            drag_ = Drag::Rotate;
        } else if (button == GLFW_MOUSE_BUTTON_RIGHT) {
            drag_ = Drag::Dolly;
        }
    }

    void onCursor(double x, double y) {
        const glm::vec2 delta(float(x - lastCursor_.x), float(y - lastCursor_.y));
        lastCursor_ = {x, y};
        int windowWidth = 1, windowHeight = 1;
        glfwGetWindowSize(window_, &windowWidth, &windowHeight);
        const float viewHeight = float(windowHeight);
        switch (drag_) {
            case Drag::None: break;
            case Drag::Rotate:
                if (controller_.mode == NavigationMode::Orbit) controller_.orbit(delta, viewHeight);
                else controller_.look(delta, viewHeight);
                break;
            case Drag::Pan: controller_.pan(delta, viewHeight); break;
            case Drag::Dolly: controller_.dolly(-delta.y / 20.0f); break;
            case Drag::Scrub: scrubTo(x); break;
        }
    }

    void onScroll(double steps) { controller_.dolly(float(steps)); }

    enum class Drag { None, Rotate, Pan, Dolly, Scrub };

    const Options& options_;
    const engine::Scene& scene_;
    const engine::Registry& registry_;
    GLFWwindow* window_;
    std::filesystem::path shaderFolder_;
    engine::gl::SceneRenderer renderer_;
    engine::gl::TextOverlay overlay_;
    CameraController controller_;
    engine::gl::DrawOptions drawOptions_;
    engine::EvaluatedScene evaluated_;
    int evaluatedFrame_ = 0;
    int cameraIndex_ = 0;
    double frame_ = 0.0;
    bool playing_ = false;
    bool showHelp_ = false;
    double frameMs_ = 0.0;
    NavigationQuality quality_{options_.frameTimeTargetMs};
    double drawnScale_ = 1.0;    // of the last frame drawn
    int drawnSamples_ = 1;       // MSAA samples of the last frame drawn
    bool lightsWarned_ = false;  // said once that lights beyond kMaxDrawnLights are left out
    std::uint64_t drawnRevision_ = 0;  // the camera controller's revision the last frame drew
    Drag drag_ = Drag::None;
    glm::dvec2 lastCursor_{0.0};
    std::string message_;
    std::chrono::steady_clock::time_point messageUntil_{};
    int screenshotCount_ = 0;
    bool windowShotRequested_ = false;

    std::unique_ptr<ProgressiveView> offline_;
    bool offlineActive_ = false;
    engine::Image offlineImage_;
    std::uint64_t jobRevision_ = 0;
    int jobFrame_ = 0, jobWidth_ = 0, jobHeight_ = 0;
};

}  // namespace

int runWindow(const Options& options, const engine::Scene& scene, const engine::Registry& registry) {
    if (scene.cameras.empty()) throw engine::Error("the scene has no camera; add one to \"cameras\"");
    GlfwSession session;
    // The window keeps the scene's aspect; small render sizes are enlarged to be usable.
    int width = options.width.value_or(scene.settings.width), height = options.height.value_or(scene.settings.height);
    if (!options.width && !options.height) {
        const double enlarge = std::max(1.0, 800.0 / std::max(width, height));
        width = int(std::lround(width * enlarge)), height = int(std::lround(height * enlarge));
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
#ifndef NDEBUG
    glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, GLFW_TRUE);
#endif
    // Multisampling happens in the backend's own framebuffers.
    glfwWindowHint(GLFW_SAMPLES, 0);
    const std::string title = "viewer - " + scene.file.filename().string();
    GLFWwindow* window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!window) throw engine::Error("could not open an OpenGL 3.3 core window: " + glfwMessage);
    glfwMakeContextCurrent(window);
    glfwSwapInterval(options.exitAfter ? 0 : 1);
    int status = 0;
    try {
        engine::gl::loadFunctions(reinterpret_cast<GLADloadfunc>(glfwGetProcAddress));
        App app(options, scene, registry, window);
        status = app.loop();
    } catch (...) {
        glfwDestroyWindow(window);
        throw;
    }
    glfwDestroyWindow(window);
    return status;
}

}  // namespace viewer
