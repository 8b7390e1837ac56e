#pragma once

// Shared helpers of the material, light, camera, texture and sampling tests: a HostServices
// over a registry of the built-in types, and statistical checks of samplers against their
// densities.

#include "expect_contains.h"

#include <engine/document.h>
#include <engine/image.h>
#include <engine/integrator.h>
#include <engine/properties.h>
#include <engine/registry.h>
#include <engine/texture.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace engine::test {

// What the scene loader offers factories, reduced to what shading types use: colours and
// inline texture objects (named textures belong to the scene loader and are not needed here).
class TestServices final : public HostServices {
public:
    TestServices() { registerBuiltinTypes(registry); }

    std::shared_ptr<SceneObject> create(Category category, const std::string& type,
                                        const Properties& properties) override {
        return registry.create(category, type, properties, *this);
    }

    std::shared_ptr<Texture> getTexture(const Properties& properties, std::string_view key,
                                        glm::vec3 defaultValue) override {
        if (properties.has(key) && properties.value().find(key)->isObject()) {
            return std::static_pointer_cast<Texture>(
                registry.create(Category::Texture, properties.getObject(key), *this));
        }
        return std::make_shared<ConstantTexture>(properties.getColor(key, defaultValue));
    }

    Registry registry;
};

inline Properties properties(const std::string& json, const std::filesystem::path& baseDir = {}) {
    return Properties(parseJson(json, "test.json"), "test", baseDir);
}

// Creates a built-in object of T's category from a JSON object with a "type".
template <class T>
std::shared_ptr<T> make(const std::string& json, const std::filesystem::path& baseDir = {}) {
    TestServices services;
    return std::static_pointer_cast<T>(services.registry.create(T::kCategory, properties(json, baseDir), services));
}

// The message of the SceneError `f` throws, or a test failure.
template <class F>
std::string sceneErrorOf(F&& f) {
    try {
        f();
    } catch (const SceneError& e) {
        return e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected a SceneError, got: " << e.what();
        return {};
    }
    ADD_FAILURE() << "no SceneError";
    return {};
}

// A fresh folder under the system's temporary folder, removed with its contents at the end.
class TempDir {
public:
    TempDir() {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        path_ = std::filesystem::temp_directory_path() /
                (std::string("engine_test_") + info->test_suite_name() + "_" + info->name() + "_" +
                 std::to_string(::getpid()));
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ignored;
        std::filesystem::remove_all(path_, ignored);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

// A black image, built field by field so that the tests need nothing of Image but its layout.
inline Image blankImage(int width, int height, int channels) {
    Image image;
    image.width = width;
    image.height = height;
    image.channels = channels;
    image.pixels.assign(std::size_t(width) * std::size_t(height) * std::size_t(channels), 0.0f);
    return image;
}

inline glm::vec3 sphericalDirection(float cosTheta, float phi) {
    const float sinTheta = std::sqrt(std::max(0.0f, 1.0f - cosTheta * cosTheta));
    return {sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta};
}

// The integral over the unit sphere of f(direction), by the midpoint rule on a grid that is
// uniform in theta and phi (fine enough near the poles for peaked lobes).
inline double integrateSphere(const std::function<double(const glm::vec3&)>& f, int thetaSteps = 1024,
                              int phiSteps = 1024) {
    double sum = 0.0;
    const double dTheta = M_PI / thetaSteps, dPhi = 2.0 * M_PI / phiSteps;
    for (int i = 0; i < thetaSteps; ++i) {
        const double theta = (i + 0.5) * dTheta;
        const double weight = std::sin(theta) * dTheta * dPhi;
        for (int j = 0; j < phiSteps; ++j) {
            const double phi = (j + 0.5) * dPhi;
            sum += weight * f(sphericalDirection(float(std::cos(theta)), float(phi)));
        }
    }
    return sum;
}

// Pearson's chi-square test of a direction sampler against the density it claims. Bins are
// cells uniform in (theta, phi) over the whole sphere (small near the poles, where lobes
// around the normal concentrate), plus one bin for "no sample"
// (absorbed samples), whose expected share is 1 - the integral of the density. Bins expected
// to hold fewer than 5 samples are pooled. Returns true if the statistic is below the 0.1%
// quantile, i.e. a correct sampler fails one seed in a thousand.
struct ChiSquareResult {
    bool passed = false;
    double statistic = 0.0;
    int degreesOfFreedom = 0;
    double densityIntegral = 0.0;
};

inline ChiSquareResult chiSquareDirections(const std::function<std::optional<glm::vec3>(glm::vec2, float)>& sample,
                                           const std::function<double(const glm::vec3&)>& pdf,
                                           int sampleCount = 400000, int thetaBins = 40, int phiBins = 80,
                                           std::uint64_t seed = 7) {
    std::vector<double> observed(std::size_t(thetaBins * phiBins) + 1, 0.0);
    Rng rng(seed);
    for (int i = 0; i < sampleCount; ++i) {
        const glm::vec2 u = rng.next2D();
        const std::optional<glm::vec3> w = sample(u, rng.next1D());
        if (!w) {
            observed.back() += 1.0;
            continue;
        }
        const float theta = std::acos(std::clamp(w->z, -1.0f, 1.0f));
        float phi = std::atan2(w->y, w->x);
        if (phi < 0.0f) phi += 2.0f * float(M_PI);
        const int ci = std::clamp(int(theta / float(M_PI) * float(thetaBins)), 0, thetaBins - 1);
        const int pi = std::clamp(int(phi / (2.0f * float(M_PI)) * float(phiBins)), 0, phiBins - 1);
        observed[std::size_t(ci * phiBins + pi)] += 1.0;
    }
    // Expected counts: the density integrated over each bin with 8 x 8 midpoint sub-cells.
    std::vector<double> expected(observed.size(), 0.0);
    constexpr int kSub = 8;
    const double dTheta = M_PI / thetaBins / kSub, dPhi = 2.0 * M_PI / phiBins / kSub;
    double total = 0.0;
    for (int ci = 0; ci < thetaBins; ++ci) {
        for (int pi = 0; pi < phiBins; ++pi) {
            double integral = 0.0;
            for (int a = 0; a < kSub; ++a) {
                for (int b = 0; b < kSub; ++b) {
                    const double theta = (ci * kSub + a + 0.5) * dTheta;
                    const double phi = (pi * kSub + b + 0.5) * dPhi;
                    integral += pdf(sphericalDirection(float(std::cos(theta)), float(phi))) * std::sin(theta) * dTheta * dPhi;
                }
            }
            expected[std::size_t(ci * phiBins + pi)] = integral * sampleCount;
            total += integral;
        }
    }
    expected.back() = std::max(0.0, 1.0 - total) * sampleCount;

    ChiSquareResult result;
    result.densityIntegral = total;
    double pooledObserved = 0.0, pooledExpected = 0.0;
    int bins = 0;
    for (std::size_t i = 0; i < observed.size(); ++i) {
        if (expected[i] < 5.0) {
            pooledObserved += observed[i];
            pooledExpected += expected[i];
            continue;
        }
        const double d = observed[i] - expected[i];
        result.statistic += d * d / expected[i];
        ++bins;
    }
    if (pooledExpected >= 5.0) {
        const double d = pooledObserved - pooledExpected;
        result.statistic += d * d / pooledExpected;
        ++bins;
    } else if (pooledObserved > 10.0 + 10.0 * pooledExpected) {
        result.statistic = INFINITY;  // samples where the density says there are none
    }
    result.degreesOfFreedom = std::max(1, bins - 1);
    // Wilson-Hilferty approximation of the chi-square quantile at p = 0.999 (z = 3.09).
    const double k = result.degreesOfFreedom;
    const double q = 1.0 - 2.0 / (9.0 * k) + 3.09 * std::sqrt(2.0 / (9.0 * k));
    result.passed = result.statistic < k * q * q * q;
    return result;
}

// Sets or clears an environment variable for one test and restores it afterwards.
class ScopedEnvironment {
public:
    ScopedEnvironment(const char* name, std::optional<std::string> value) : name_(name) {
        if (const char* old = std::getenv(name)) old_ = old;
        apply(value);
    }
    ~ScopedEnvironment() { apply(old_); }
    ScopedEnvironment(const ScopedEnvironment&) = delete;
    ScopedEnvironment& operator=(const ScopedEnvironment&) = delete;

private:
    void apply(const std::optional<std::string>& value) {
        if (value) setenv(name_, value->c_str(), 1);
        else unsetenv(name_);
    }
    const char* name_;
    std::optional<std::string> old_;
};

}  // namespace engine::test
