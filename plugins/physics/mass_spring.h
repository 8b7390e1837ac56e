#pragma once

// A mass-spring system: point masses joined by linear springs (Hooke's law along the spring),
// some masses pinned, and the two explicit time integrators the cloth uses, with the time-step
// bounds beyond which they blow up. The topology is built once and immutable; positions and
// velocities live in the caller's state.

#include <engine/math.h>
#include <engine/simulation.h>

#include <cstdint>
#include <span>
#include <vector>

namespace physics {

struct Spring {
    std::uint32_t a = 0, b = 0;
    float restLength = 0.0f;  // metres, > 0
    float stiffness = 0.0f;   // N/m, >= 0
};

enum class Integrator : std::uint8_t {
    // v += h a(x, v); x += h v (the new velocity). Conserves a modified energy: an undamped
    // oscillator's energy stays bounded for h < 2 / omega.
    SymplecticEuler,
    // x += h v (the old velocity); v += h a(x, v). Multiplies an undamped oscillator's energy
    // by 1 + (h omega)^2 every step: stable only with enough damping (h < damping / omega^2).
    ExplicitEuler,
    // Linearised backward Euler (Baraff and Witkin 1998), solved by conjugate gradients
    // (implicit_euler.h): stable for any step on springs, at the price of numerical damping.
    ImplicitEuler,
};

class MassSpringSystem {
public:
    // Throws InvalidSetting naming "mass" for a mass that is not positive and finite, and
    // "springs" for a spring of zero (or non-finite) rest length, negative stiffness, or an
    // end out of range or equal to the other end.
    MassSpringSystem(std::vector<float> masses, std::vector<Spring> springs, std::vector<bool> pinned);

    std::size_t size() const { return masses_.size(); }
    const std::vector<Spring>& springs() const { return springs_; }
    bool pinned(std::size_t vertex) const { return pinned_[vertex]; }
    float mass(std::size_t vertex) const { return masses_[vertex]; }

    // forces[i] = the sum of the spring forces on vertex i (resized to size()). Each vertex
    // gathers its own springs, so chunks write disjoint data and the bits do not depend on the
    // thread count.
    void springForces(const std::vector<glm::vec3>& positions, std::vector<glm::vec3>& forces,
                      const engine::StepContext& context) const;

    // One step of length h of an explicit integrator (symplectic or explicit Euler; implicit
    // Euler is ImplicitEulerSolver's) with the given total forces (springs and anything
    // else), a mass-proportional damping rate (1/s) applied implicitly (v /= 1 + h damping,
    // which never adds energy) and pinned vertices held still.
    void advance(Integrator integrator, std::vector<glm::vec3>& positions, std::vector<glm::vec3>& velocities,
                 const std::vector<glm::vec3>& forces, float damping, float h, const engine::StepContext& context) const;

    // An upper bound of the system's highest angular frequency (rad/s): omega_max^2 is at most
    // the largest eigenvalue of M^-1 K, which Gershgorin's theorem bounds by
    // max over free vertices of 2 (sum of the stiffnesses of its springs) / mass.
    double maxAngularFrequency() const;
    // The largest step the integrator is stable with, from maxAngularFrequency(): symplectic
    // Euler 2 / omega_max (for any damping); explicit Euler damping / omega_max^2; implicit
    // Euler infinity.
    double stableStep(Integrator integrator, double damping) const;

    double kineticEnergy(const std::vector<glm::vec3>& velocities) const;
    double potentialEnergy(const std::vector<glm::vec3>& positions) const;  // of the springs

    // A spring as one of its ends sees it: the other end, the rest length and the stiffness.
    struct Neighbour {
        std::uint32_t vertex;
        float restLength;
        float stiffness;
    };
    // Vertex i's springs, each seen from i, in the order springForces() adds them.
    std::span<const Neighbour> neighbours(std::size_t vertex) const {
        return {neighbours_.data() + first_[vertex], neighbours_.data() + first_[vertex + 1]};
    }
    // Where vertex i's springs start in the concatenation of every vertex's neighbours()
    // (firstNeighbour(size()) is their count): for data kept per spring end.
    std::size_t firstNeighbour(std::size_t vertex) const { return first_[vertex]; }

private:
    std::vector<float> masses_;
    std::vector<Spring> springs_;
    std::vector<bool> pinned_;
    // Each vertex's springs as seen from it, in compressed rows: neighbours_[first_[i] .. first_[i + 1]).
    std::vector<std::uint32_t> first_;
    std::vector<Neighbour> neighbours_;
};

// Runs body(begin, end) over the chunks of [0, count) through the context, or directly when
// there is only one chunk (the same chunking, without waking the thread pool for small systems).
void forChunks(const engine::StepContext& context, std::size_t count, std::size_t grain,
               const std::function<void(std::size_t, std::size_t)>& body);

}  // namespace physics
