// CCD and FABRIK with joint limits (plugins/character/ik_jobs.h): random reachable targets
// reached within the tolerance without limits, every joint inside its limit with them (checked
// from the output positions and rotations by the definitions in ik_jobs.h, computed here),
// unreachable targets giving the stretched chain, and the inputs each job refuses.

#include <ik_jobs.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace character;

namespace {

constexpr float kPi = 3.14159265358979f;

struct Solved {
    std::vector<glm::vec3> positions;
    std::vector<glm::quat> rotations;
    int iterations = 0;
    bool reached = false;
};

template <typename Job>
Solved solve(const std::vector<glm::vec3>& chain, const std::vector<JointLimit>& limits, const glm::vec3& target, int maxIterations,
             glm::vec3 rootDirection = glm::vec3(0.0f)) {
    Solved s;
    s.positions.resize(chain.size());
    s.rotations.resize(chain.size() - 1);
    Job job;
    job.chain = chain;
    job.limits = limits;
    job.rootDirection = rootDirection;
    job.target = target;
    job.maxIterations = maxIterations;
    job.output = s.positions;
    job.rotations = s.rotations;
    job.iterations = &s.iterations;
    job.reached = &s.reached;
    EXPECT_TRUE(job.run());
    return s;
}

struct RandomChain {
    std::mt19937 rng;
    std::uniform_real_distribution<float> coordinate{-1.0f, 1.0f};
    explicit RandomChain(unsigned seed) : rng(seed) {}

    glm::vec3 vector() { return {coordinate(rng), coordinate(rng), coordinate(rng)}; }
    // A chain of `links` links 0.2 to 1.7 long, bent at random.
    std::vector<glm::vec3> chain(int links) {
        std::vector<glm::vec3> chain{vector()};
        for (int i = 0; i < links; ++i) {
            glm::vec3 link = vector();
            if (glm::length(link) < 0.2f) link = glm::vec3(0.3f, 0.1f, 0.0f);
            chain.push_back(chain.back() + link);
        }
        return chain;
    }
};

float totalLength(const std::vector<glm::vec3>& chain) {
    float total = 0.0f;
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) total += glm::length(chain[i + 1] - chain[i]);
    return total;
}

void expectLinkLengthsKept(const std::vector<glm::vec3>& chain, const Solved& s) {
    EXPECT_EQ(s.positions[0], chain[0]);
    for (std::size_t i = 0; i + 1 < chain.size(); ++i)
        EXPECT_NEAR(glm::length(s.positions[i + 1] - s.positions[i]), glm::length(chain[i + 1] - chain[i]), 1e-5f) << "link " << i;
}

// rotations[i] takes link i's input direction to its output one.
void expectRotationsMatchPositions(const std::vector<glm::vec3>& chain, const Solved& s) {
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
        const glm::vec3 input = glm::normalize(chain[i + 1] - chain[i]), output = glm::normalize(s.positions[i + 1] - s.positions[i]);
        EXPECT_LT(glm::length(s.rotations[i] * input - output), 1e-5f) << "link " << i;
    }
}

// Every joint inside its limit, by ik_jobs.h's definitions: the angle between a ball joint's
// link and its parent direction at most the cone; a hinge joint's link perpendicular to its
// axis (the input axis turned by the parent link's rotation), at a signed angle about it from
// the parent direction within the range, and its local rotation a pure turn about the axis.
void expectWithinLimits(const std::vector<glm::vec3>& chain, const std::vector<JointLimit>& limits, const Solved& s, const std::string& what) {
    const float slack = 2e-4f;  // radians
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
        const glm::vec3 link = glm::normalize(s.positions[i + 1] - s.positions[i]);
        const glm::vec3 parent = i == 0 ? glm::normalize(chain[1] - chain[0]) : glm::normalize(s.positions[i] - s.positions[i - 1]);
        const JointLimit& limit = limits[i];
        if (limit.type == JointLimit::Type::Ball) {
            const float angle = std::acos(std::clamp(glm::dot(parent, link), -1.0f, 1.0f));
            EXPECT_LE(angle, limit.cone + slack) << what << " ball joint " << i;
        } else if (limit.type == JointLimit::Type::Hinge) {
            const glm::quat parentRotation = i == 0 ? glm::quat(1, 0, 0, 0) : s.rotations[i - 1];
            const glm::vec3 axis = glm::normalize(parentRotation * limit.axis);
            EXPECT_LT(std::abs(glm::dot(axis, link)), slack) << what << " hinge joint " << i << " off its plane";
            float angle = std::atan2(glm::dot(glm::cross(parent, link), axis), glm::dot(parent, link));
            if (angle < limit.minAngle - slack) angle += 2.0f * kPi;  // -pi and pi are one angle
            EXPECT_GE(angle, limit.minAngle - slack) << what << " hinge joint " << i;
            EXPECT_LE(angle, limit.maxAngle + slack) << what << " hinge joint " << i;
            const glm::quat local = glm::inverse(parentRotation) * s.rotations[i];
            const glm::vec3 turnAxis(local.x, local.y, local.z);
            EXPECT_LT(glm::length(glm::cross(turnAxis, glm::normalize(limit.axis))), 1e-4f) << what << " hinge joint " << i << " twisted";
        }
    }
}

// Random limits for a chain: hinges about the axis its input bends around (perpendicular to
// the parent direction and the link, as ik_jobs.h requires), ball joints, free joints.
std::vector<JointLimit> randomLimits(RandomChain& random, const std::vector<glm::vec3>& chain) {
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    std::vector<JointLimit> limits;
    for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
        const glm::vec3 parent = i == 0 ? glm::normalize(chain[1] - chain[0]) : glm::normalize(chain[i] - chain[i - 1]);
        const glm::vec3 link = glm::normalize(chain[i + 1] - chain[i]);
        const float kind = unit(random.rng);
        if (kind < 0.45f && glm::length(glm::cross(parent, link)) > 0.1f) {
            const float lo = -kPi + 2.0f * kPi * unit(random.rng), hi = std::min(kPi, lo + 0.2f + 2.0f * unit(random.rng));
            limits.push_back(JointLimit::hinge(glm::normalize(glm::cross(parent, link)), lo, hi));
        } else if (kind < 0.9f) {
            limits.push_back(JointLimit::ball(0.1f + 1.2f * unit(random.rng)));
        } else {
            limits.push_back({});
        }
    }
    return limits;
}

}  // namespace

TEST(CcdJob, ReachesRandomReachableTargetsKeepingLinkLengths) {
    RandomChain random(31);
    int reached = 0;
    for (int trial = 0; trial < 50; ++trial) {
        const std::vector<glm::vec3> chain = random.chain(5);
        const glm::vec3 direction = glm::normalize(random.vector() + glm::vec3(0.0f, 0.0f, 0.01f));
        const glm::vec3 target = chain[0] + 0.8f * totalLength(chain) * std::abs(random.coordinate(random.rng)) * direction;
        const Solved s = solve<CcdJob>(chain, {}, target, 1000);
        reached += s.reached;
        EXPECT_LT(glm::length(s.positions.back() - target), 1e-5f) << "trial " << trial << " after " << s.iterations << " passes";
        expectLinkLengthsKept(chain, s);
        expectRotationsMatchPositions(chain, s);
    }
    EXPECT_EQ(reached, 50);
}

TEST(LimitedFabrikJob, WithoutLimitsReachesRandomReachableTargets) {
    RandomChain random(32);
    for (int trial = 0; trial < 50; ++trial) {
        const std::vector<glm::vec3> chain = random.chain(5);
        const glm::vec3 direction = glm::normalize(random.vector() + glm::vec3(0.0f, 0.0f, 0.01f));
        const glm::vec3 target = chain[0] + 0.8f * totalLength(chain) * std::abs(random.coordinate(random.rng)) * direction;
        const Solved s = solve<LimitedFabrikJob>(chain, {}, target, 500);
        EXPECT_TRUE(s.reached) << "trial " << trial;
        EXPECT_LT(glm::length(s.positions.back() - target), 1e-5f) << "trial " << trial;
        expectLinkLengthsKept(chain, s);
        expectRotationsMatchPositions(chain, s);
    }
}

template <typename Job>
void expectStretchedTowardsUnreachableTargets() {
    RandomChain random(33);
    for (int trial = 0; trial < 20; ++trial) {
        const std::vector<glm::vec3> chain = random.chain(4);
        const glm::vec3 direction = glm::normalize(random.vector() + glm::vec3(0.0f, 0.01f, 0.0f));
        const glm::vec3 target = chain[0] + 1.5f * totalLength(chain) * direction;
        const Solved s = solve<Job>(chain, {}, target, 64);
        EXPECT_FALSE(s.reached);
        float along = 0.0f;
        for (std::size_t i = 0; i + 1 < chain.size(); ++i) {
            along += glm::length(chain[i + 1] - chain[i]);
            EXPECT_LT(glm::length(s.positions[i + 1] - (chain[0] + along * direction)), 1e-5f) << "trial " << trial << " joint " << i + 1;
        }
        expectRotationsMatchPositions(chain, s);
    }
}

TEST(CcdJob, UnreachableTargetsGiveTheChainStretchedTowardsThem) { expectStretchedTowardsUnreachableTargets<CcdJob>(); }
TEST(LimitedFabrikJob, UnreachableTargetsGiveTheChainStretchedTowardsThem) { expectStretchedTowardsUnreachableTargets<LimitedFabrikJob>(); }

template <typename Job>
void expectEveryJointWithinItsLimit(unsigned seed) {
    RandomChain random(seed);
    for (int trial = 0; trial < 100; ++trial) {
        const std::vector<glm::vec3> chain = random.chain(2 + trial % 6);
        const std::vector<JointLimit> limits = randomLimits(random, chain);
        // Near and far targets: the solvers leave the chain somewhere different each time.
        const glm::vec3 target = chain[0] + 1.2f * totalLength(chain) * random.vector();
        const Solved s = solve<Job>(chain, limits, target, 1 + trial % 40);
        expectLinkLengthsKept(chain, s);
        expectRotationsMatchPositions(chain, s);
        expectWithinLimits(chain, limits, s, "trial " + std::to_string(trial));
    }
}

TEST(CcdJob, EveryJointStaysWithinItsLimit) { expectEveryJointWithinItsLimit<CcdJob>(41); }
TEST(LimitedFabrikJob, EveryJointStaysWithinItsLimit) { expectEveryJointWithinItsLimit<LimitedFabrikJob>(42); }

// A planar arm of hinges (a finger: each joint bends one way only, 0 to 90 degrees) reaching
// targets it can reach within its limits: targets made by bending it at random allowed angles.
template <typename Job>
void expectPlanarHingeArmReachesAllowedTargets(int percentReached) {
    std::mt19937 rng(51);
    std::uniform_real_distribution<float> bend(0.0f, kPi / 2.0f);
    const std::vector<glm::vec3> chain{{0, 0, 0}, {1, 0, 0}, {1.8f, 0, 0}, {2.4f, 0, 0}, {2.8f, 0, 0}};
    const std::vector<JointLimit> limits(4, JointLimit::hinge({0, 0, 1}, 0.0f, kPi / 2.0f));
    const float lengths[] = {1.0f, 0.8f, 0.6f, 0.4f};
    int reached = 0;
    const int trials = 50;
    for (int trial = 0; trial < trials; ++trial) {
        glm::vec3 target(0.0f);
        float heading = 0.0f;
        for (float length : lengths) {
            heading += bend(rng);
            target += length * glm::vec3(std::cos(heading), std::sin(heading), 0.0f);
        }
        const Solved s = solve<Job>(chain, limits, target, 500);
        reached += glm::length(s.positions.back() - target) < 1e-3f;
        expectWithinLimits(chain, limits, s, "trial " + std::to_string(trial));
    }
    // Limited solvers can stall against a limit; most allowed targets are still reached (CCD
    // reached all 50 and FABRIK 40 when this was written).
    EXPECT_GE(reached, trials * percentReached / 100);
    std::printf("%d of %d allowed targets reached within 1e-3\n", reached, trials);
}

TEST(CcdJob, PlanarHingeArmReachesTargetsWithinItsLimits) { expectPlanarHingeArmReachesAllowedTargets<CcdJob>(90); }
TEST(LimitedFabrikJob, PlanarHingeArmReachesTargetsWithinItsLimits) { expectPlanarHingeArmReachesAllowedTargets<LimitedFabrikJob>(70); }

// The root's limit is relative to rootDirection: a ball of 30 degrees about +y keeps the first
// link within 30 degrees of up whatever the target.
TEST(CcdJob, RootLimitIsRelativeToTheRootDirection) {
    const std::vector<glm::vec3> chain{{0, 0, 0}, {0, 1, 0}, {0, 2, 0}};
    const std::vector<JointLimit> limits{JointLimit::ball(kPi / 6.0f), {}};
    const Solved s = solve<CcdJob>(chain, limits, glm::vec3(2, 0, 0), 100, glm::vec3(0, 1, 0));
    const glm::vec3 first = glm::normalize(s.positions[1] - s.positions[0]);
    EXPECT_LE(std::acos(first.y), kPi / 6.0f + 1e-4f);
    EXPECT_GT(std::acos(first.y), kPi / 6.0f - 1e-3f);  // pressed against the limit, towards the target
    EXPECT_GT(first.x, 0.0f);
}

TEST(IkChain, RefusesInconsistentInputsAndLeavesTheOutputs) {
    const std::vector<glm::vec3> chain{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}};
    std::vector<glm::vec3> output(3, glm::vec3(7.0f));
    std::vector<glm::quat> rotations(2);
    const auto refused = [&](auto change) {
        CcdJob ccd;
        ccd.chain = chain;
        ccd.target = glm::vec3(0.5f, 0.5f, 0.0f);
        ccd.output = output;
        ccd.rotations = rotations;
        change(ccd);
        LimitedFabrikJob fabrik;
        static_cast<IkChain&>(fabrik) = ccd;
        return !ccd.run() && !fabrik.run();
    };
    EXPECT_FALSE(refused([](IkChain&) {}));  // the base case runs
    std::fill(output.begin(), output.end(), glm::vec3(7.0f));
    const std::vector<glm::vec3> oneJoint{{0, 0, 0}}, repeated{{0, 0, 0}, {0, 0, 0}, {1, 0, 0}};
    const std::vector<JointLimit> oneLimit{JointLimit::ball(1.0f)};
    const std::vector<JointLimit> badCone{JointLimit::ball(-0.1f), {}}, wideCone{JointLimit::ball(4.0f), {}};
    const std::vector<JointLimit> reversedHinge{{}, JointLimit::hinge({0, 0, 1}, 0.5f, 0.2f)};
    const std::vector<JointLimit> wideHinge{{}, JointLimit::hinge({0, 0, 1}, -4.0f, 0.2f)};
    const std::vector<JointLimit> slantedHinge{{}, JointLimit::hinge(glm::normalize(glm::vec3(0, 0.1f, 1)), 0.0f, 1.0f)};
    const std::vector<JointLimit> zeroAxis{{}, JointLimit::hinge({0, 0, 0}, 0.0f, 1.0f)};
    const float nan = std::nanf("");
    EXPECT_TRUE(refused([&](IkChain& j) { j.chain = oneJoint; }));
    EXPECT_TRUE(refused([&](IkChain& j) { j.chain = repeated; }));
    EXPECT_TRUE(refused([&](IkChain& j) { j.output = std::span<glm::vec3>(output).first(2); }));
    EXPECT_TRUE(refused([&](IkChain& j) { j.rotations = std::span<glm::quat>(rotations).first(1); }));
    EXPECT_TRUE(refused([&](IkChain& j) { j.limits = oneLimit; }));
    EXPECT_TRUE(refused([&](IkChain& j) { j.limits = badCone; }));
    EXPECT_TRUE(refused([&](IkChain& j) { j.limits = wideCone; }));
    EXPECT_TRUE(refused([&](IkChain& j) { j.limits = reversedHinge; }));
    EXPECT_TRUE(refused([&](IkChain& j) { j.limits = wideHinge; }));
    EXPECT_TRUE(refused([&](IkChain& j) { j.limits = slantedHinge; }));
    EXPECT_TRUE(refused([&](IkChain& j) { j.limits = zeroAxis; }));
    EXPECT_TRUE(refused([&](IkChain& j) { j.target.x = nan; }));
    EXPECT_TRUE(refused([&](IkChain& j) { j.rootDirection.y = nan; }));
    EXPECT_TRUE(refused([&](IkChain& j) { j.tolerance = -1.0f; }));
    EXPECT_TRUE(refused([&](IkChain& j) { j.maxIterations = 0; }));
    for (const glm::vec3& p : output) EXPECT_EQ(p, glm::vec3(7.0f));
}
