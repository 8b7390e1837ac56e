// CSG ray throughput against Embree tracing the same shapes natively, in one process, and how
// the cost of a CSG solid grows with its number of parts and the order they are written in,
// against POV-Ray.
//
//   build/bin/csg_bench [--width W] [--height H] [--repeats N] [--no-povray]
//                                                      (default 1920 x 1080, 3)
//
// Like with like: each CSG solid is traced as Embree user geometry whose callbacks are the csg
// plugin's CsgShape::intersect / occluded, exactly as the engine's accelerator attaches
// procedural shapes, and the same shape natively in a second Embree scene: a ball (a CSG tree
// of one sphere) against Embree's built-in sphere of the same radius (the same silhouette
// exactly), and the notes' tree of scenes/csg-notes.json and the 50-primitive machined part of
// scenes/csg-machined-part.json against their tessellation (csg::tessellate, the viewer's mesh,
// chord error 1e-4 of the diagonal) as an Embree triangle mesh (the same silhouette within
// that). The same pixel-centre camera rays framing the solid go through both with rtcIntersect1
// over 32x32 tiles on every core; "shadow" adds one occlusion ray per hit towards a point
// light, counted as a ray. Each line prints both sides' rays per second (the best of N repeats),
// the pixels each side hits, the pixels only one of them hits, and the ratio csg / native of
// rays per second: what tracing the exact tree costs against Embree's own primitive or a
// triangle mesh of the same picture.
//
// Then the scaling cases (docs/csg.md, "Grouping the operands"), traced at two thirds of the
// image size (1280 x 720 by default) with one pixel-centre ray per pixel: a union of 64 and of
// 4096 random parts (each a sphere minus a box over one corner, at the same density, so the
// 4096 fill a cube four times as wide), and a plate minus 1024 through-holes written row by row
// and shuffled. Each prints the time to build the solid (grouping included) and to trace it,
// and, if POV-Ray is installed (/usr/bin/povray, or not with --no-povray), POV-Ray 3.7's trace
// time for the same scene written as a .pov file.

#include <csg/csg_shape.h>
#include <csg/scene_solids.h>
#include <csg/tessellate.h>

#include <engine/math.h>

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

struct Options {
    int width = 1920;
    int height = 1080;
    int repeats = 3;
    bool povray = true;
};

Options parseArguments(int argc, char** argv) {
    Options options;
    for (int i = 1; i < argc; i += 2) {
        if (!std::strcmp(argv[i], "--no-povray")) {
            options.povray = false;
            --i;
            continue;
        }
        if (i + 1 >= argc) {
            std::fprintf(stderr, "csg_bench: %s needs a value\n", argv[i]);
            std::exit(2);
        }
        const int value = std::atoi(argv[i + 1]);
        if (value <= 0) {
            std::fprintf(stderr, "csg_bench: %s needs a positive integer\n", argv[i]);
            std::exit(2);
        }
        if (!std::strcmp(argv[i], "--width")) options.width = value;
        else if (!std::strcmp(argv[i], "--height")) options.height = value;
        else if (!std::strcmp(argv[i], "--repeats")) options.repeats = value;
        else {
            std::fprintf(stderr, "csg_bench: unknown option %s\n", argv[i]);
            std::exit(2);
        }
    }
    return options;
}

// The engine accelerator's user-geometry callbacks, for one shape in local space.
void shapeBounds(const RTCBoundsFunctionArguments* args) {
    const auto* shape = static_cast<const engine::Shape*>(args->geometryUserPtr);
    const engine::Bounds3 b = shape->bounds();
    *args->bounds_o = {b.lower.x, b.lower.y, b.lower.z, 0.0f, b.upper.x, b.upper.y, b.upper.z, 0.0f};
}

void shapeIntersect(const RTCIntersectFunctionNArguments* args) {
    if (!args->valid[0]) return;
    const auto* shape = static_cast<const engine::Shape*>(args->geometryUserPtr);
    RTCRayHit* rayHit = reinterpret_cast<RTCRayHit*>(args->rayhit);
    RTCRay& r = rayHit->ray;
    const engine::Ray ray{{r.org_x, r.org_y, r.org_z}, {r.dir_x, r.dir_y, r.dir_z}, r.tnear, r.tfar, r.time};
    engine::ShapeHit hit;
    if (!shape->intersect(ray, args->primID, hit)) return;
    r.tfar = hit.t;
    rayHit->hit.Ng_x = hit.geometricNormal.x;
    rayHit->hit.Ng_y = hit.geometricNormal.y;
    rayHit->hit.Ng_z = hit.geometricNormal.z;
    rayHit->hit.primID = args->primID;
    rayHit->hit.geomID = args->geomID;
}

void shapeOccluded(const RTCOccludedFunctionNArguments* args) {
    if (!args->valid[0]) return;
    const auto* shape = static_cast<const engine::Shape*>(args->geometryUserPtr);
    RTCRay* r = reinterpret_cast<RTCRay*>(args->ray);
    const engine::Ray ray{{r->org_x, r->org_y, r->org_z}, {r->dir_x, r->dir_y, r->dir_z}, r->tnear, r->tfar, r->time};
    if (shape->occluded(ray, args->primID)) r->tfar = -engine::kInfinity;
}

struct Camera {
    glm::vec3 eye, forward, right, up;
    float tanHalf;
};

Camera framing(const csg::Box& box) {
    const glm::vec3 centre(0.5 * (box.lower + box.upper));
    const float radius = 0.5f * float(box.diagonal());
    Camera c;
    c.tanHalf = std::tan(engine::radians(40.0f) * 0.5f);
    c.eye = centre + (radius / std::sin(engine::radians(20.0f))) * glm::normalize(glm::vec3(0.6f, 0.55f, 0.8f));
    c.forward = glm::normalize(centre - c.eye);
    c.right = glm::normalize(glm::cross(c.forward, glm::vec3(0, 1, 0)));
    c.up = glm::cross(c.right, c.forward);
    return c;
}

// Seconds to trace every pixel-centre ray (and a shadow ray per hit); `hits` counts hits and
// `mask` (one entry per pixel) says which pixels hit.
double trace(RTCScene scene, const Camera& camera, const Options& options, bool shadows, const glm::vec3& light,
             std::size_t& hits, std::vector<std::uint8_t>& mask) {
    const int w = options.width, h = options.height, tilesX = (w + 31) / 32, tiles = tilesX * ((h + 31) / 32);
    const float aspect = float(w) / float(h);
    mask.assign(std::size_t(w) * h, 0);
    std::atomic<std::size_t> count{0};
    const auto start = std::chrono::steady_clock::now();
    tbb::parallel_for(0, tiles, [&](int tile) {
        const int x0 = (tile % tilesX) * 32, y0 = (tile / tilesX) * 32;
        std::size_t local = 0;
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        for (int y = y0; y < std::min(y0 + 32, h); ++y)
            for (int x = x0; x < std::min(x0 + 32, w); ++x) {
                const float sx = (2.0f * (x + 0.5f) / w - 1.0f) * camera.tanHalf * aspect;
                const float sy = (1.0f - 2.0f * (y + 0.5f) / h) * camera.tanHalf;
                const glm::vec3 d = glm::normalize(camera.forward + sx * camera.right + sy * camera.up);
                RTCRayHit rh{};
                rh.ray = {camera.eye.x, camera.eye.y, camera.eye.z, 0.0f, d.x, d.y, d.z, 0.0f, engine::kInfinity, 0xffffffffu, 0, 0};
                rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                rtcIntersect1(scene, &context, &rh);
                if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
                ++local;
                mask[std::size_t(y) * w + x] = 1;
                if (!shadows) continue;
                const glm::vec3 n = glm::normalize(glm::vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
                const glm::vec3 p = camera.eye + rh.ray.tfar * d + 1e-4f * n * (glm::dot(n, d) < 0.0f ? 1.0f : -1.0f);
                const glm::vec3 toLight = light - p;
                const float distance = glm::length(toLight);
                RTCRay shadow = {p.x, p.y, p.z, 0.0f, toLight.x / distance, toLight.y / distance, toLight.z / distance,
                                 0.0f, distance * (1.0f - 1e-4f), 0xffffffffu, 0, 0};
                rtcOccluded1(scene, &context, &shadow);
            }
        count += local;
    });
    hits = count;
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

RTCScene csgScene(RTCDevice device, const engine::Shape& shape) {
    RTCScene scene = rtcNewScene(device);
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geometry, 1);
    rtcSetGeometryUserData(geometry, const_cast<engine::Shape*>(&shape));
    rtcSetGeometryBoundsFunction(geometry, shapeBounds, nullptr);
    rtcSetGeometryIntersectFunction(geometry, shapeIntersect);
    rtcSetGeometryOccludedFunction(geometry, shapeOccluded);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene);
    return scene;
}

RTCScene commitWith(RTCDevice device, RTCGeometry geometry) {
    RTCScene scene = rtcNewScene(device);
    rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene);
    return scene;
}

// Embree's built-in sphere.
RTCScene sphereScene(RTCDevice device, const glm::dvec3& centre, double radius) {
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
    auto* point = static_cast<float*>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
    point[0] = float(centre.x);
    point[1] = float(centre.y);
    point[2] = float(centre.z);
    point[3] = float(radius);
    return commitWith(device, geometry);
}

// An Embree triangle mesh.
RTCScene meshScene(RTCDevice device, const engine::TriangleMesh& mesh) {
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                 3 * sizeof(float), mesh.positions.size()));
    std::memcpy(vertices, mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3));
    auto* indices = static_cast<std::uint32_t*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(std::uint32_t), mesh.triangleCount()));
    std::memcpy(indices, mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t));
    return commitWith(device, geometry);
}

// ---- scaling with the number and order of parts, against POV-Ray ------------------------

// A generated solid, built through the library's n-ary operations (as the scene reader does)
// and described as POV-Ray scene language at the same time.
struct GeneratedSolid {
    std::shared_ptr<csg::Solid> solid = std::make_shared<csg::Solid>();
    std::string pov;  // the object, without camera or texture
    double buildSeconds = 0.0;
};

std::string povVector(const glm::dvec3& v) {
    char text[96];
    std::snprintf(text, sizeof text, "<%.6f, %.6f, %.6f>", v.x, v.y, v.z);
    return text;
}

csg::Affine translation(const glm::dvec3& t) {
    csg::Affine a;
    a.translation = t;
    return a;
}

// `count` parts, each a ball of radius 0.5 to 1 minus the box over its upper corner, with
// centres uniform in a cube of side 4 * cbrt(count): the density of parts stays the same.
GeneratedSolid randomParts(int count) {
    GeneratedSolid g;
    std::mt19937 random(12345);
    const double side = 4.0 * std::cbrt(double(count));
    std::uniform_real_distribution<double> place(-0.5 * side, 0.5 * side), size(0.5, 1.0);
    struct Ball {
        glm::dvec3 centre;
        double radius;
    };
    std::vector<Ball> balls;
    for (int i = 0; i < count; ++i) {
        const glm::dvec3 c(place(random), place(random), place(random));
        balls.push_back({c, size(random)});
    }
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::uint32_t> parts;
    for (const auto& [c, r] : balls) {
        const std::uint32_t ball = g.solid->addLeaf(csg::Primitive::sphere(r), translation(c));
        const std::uint32_t corner = g.solid->addLeaf(csg::Primitive::box(glm::dvec3(r)), translation(c + 0.5 * r));
        parts.push_back(g.solid->addOperation(csg::Operation::Difference, ball, corner));
    }
    g.solid->finalize(g.solid->addOperation(csg::Operation::Union, parts));
    g.buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    g.pov = "union {\n";
    for (const auto& [c, r] : balls)
        g.pov += "  difference { sphere { " + povVector(c) + ", " + std::to_string(r) + " } box { " + povVector(c) + ", " +
                 povVector(c + glm::dvec3(r)) + " } }\n";
    g.pov += "}\n";
    return g;
}

// A 32.5 x 1 x 32.5 plate minus a 32 x 32 grid of through-holes of radius 0.3, the holes in
// row order or shuffled.
GeneratedSolid plateWithHoles(bool shuffled) {
    GeneratedSolid g;
    std::vector<glm::dvec3> holes;
    for (int row = 0; row < 32; ++row)
        for (int column = 0; column < 32; ++column) holes.push_back({column - 15.5, 0.0, row - 15.5});
    if (shuffled) std::shuffle(holes.begin(), holes.end(), std::mt19937(54321));
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::uint32_t> operands{g.solid->addLeaf(csg::Primitive::box({32.5, 1.0, 32.5}), {})};
    for (const glm::dvec3& hole : holes) operands.push_back(g.solid->addLeaf(csg::Primitive::cylinder(0.3, 2.0), translation(hole)));
    g.solid->finalize(g.solid->addOperation(csg::Operation::Difference, operands));
    g.buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    g.pov = "difference {\n  box { <-16.25, -0.5, -16.25>, <16.25, 0.5, 16.25> }\n";
    for (const glm::dvec3& hole : holes)
        g.pov += "  cylinder { " + povVector(hole - glm::dvec3(0, 1, 0)) + ", " + povVector(hole + glm::dvec3(0, 1, 0)) +
                 ", 0.3 }\n";
    g.pov += "}\n";
    return g;
}

// POV-Ray's trace time for the object seen by the benchmark's camera, or NaN if it could not
// run (a plain double: GCC 12 warns falsely about std::optional in the sanitizer build). The camera is the same (POV-Ray's angle is horizontal; "right -x" makes its frame
// right-handed like the engine's), and the texture is ambient only: no lights, no shading cost.
double povrayTraceSeconds(const GeneratedSolid& g, const Camera& camera, int width, int height,
                                         const std::filesystem::path& folder) {
    const double aspect = double(width) / height;
    const double angle = 2.0 * std::atan(camera.tanHalf * aspect) * 180.0 / 3.14159265358979323846;
    const std::filesystem::path scene = folder / "scene.pov", log = folder / "povray.log";
    {
        std::ofstream out(scene);
        out << "camera { perspective location " << povVector(glm::dvec3(camera.eye)) << " look_at "
            << povVector(glm::dvec3(camera.eye + camera.forward)) << " right -x*" << aspect << " up y angle " << angle
            << " }\n"
            << "object { " << g.pov << " pigment { rgb 1 } finish { ambient 1 diffuse 0 } }\n";
    }
    const std::string command = "/usr/bin/povray -i" + scene.string() + " +W" + std::to_string(width) + " +H" +
                                std::to_string(height) + " -A -D -F -V +WL0 > " + log.string() + " 2>&1";
    const double failed = std::numeric_limits<double>::quiet_NaN();
    if (std::system(command.c_str()) != 0) return failed;
    std::ifstream in(log);
    std::string line;
    while (std::getline(in, line)) {
        if (line.find("Trace Time:") == std::string::npos) continue;
        const std::size_t open = line.rfind('(');
        if (open != std::string::npos) return std::atof(line.c_str() + open + 1);
    }
    return failed;
}

void scalingCases(RTCDevice device, const Options& options) {
    const int kWidth = std::max(1, options.width * 2 / 3), kHeight = std::max(1, options.height * 2 / 3);
    Options traced = options;
    traced.width = kWidth;
    traced.height = kHeight;
    const bool povray = options.povray && std::filesystem::exists("/usr/bin/povray");
    const std::filesystem::path folder = std::filesystem::temp_directory_path() / "csg_bench_povray";
    std::filesystem::create_directories(folder);
    std::printf("\nscaling: %dx%d, one pixel-centre ray per pixel, best of %d%s\n", kWidth, kHeight, options.repeats,
                povray ? "; POV-Ray 3.7 trace time of the same scene" : "; POV-Ray not run");
    struct Case {
        const char* label;
        GeneratedSolid (*make)();
    };
    const Case cases[] = {{"union of 64 random parts", [] { return randomParts(64); }},
                          {"union of 4096 random parts", [] { return randomParts(4096); }},
                          {"plate - 1024 holes, rows", [] { return plateWithHoles(false); }},
                          {"plate - 1024 holes, shuffled", [] { return plateWithHoles(true); }}};
    for (const Case& c : cases) {
        GeneratedSolid g = c.make();
        const csg::Solid& solid = *g.solid;
        csg::ParsedSolid parsed;
        parsed.solid = g.solid;
        parsed.materials = {nullptr};
        parsed.materialNames = {""};
        const csg::CsgShape shape(std::move(parsed));
        const Camera camera = framing(solid.bounds());
        RTCScene scene = csgScene(device, shape);
        double seconds = 1e30;
        std::size_t hits = 0;
        std::vector<std::uint8_t> mask;
        for (int r = 0; r <= options.repeats; ++r) {  // the first round warms up
            const double t = trace(scene, camera, traced, false, {}, hits, mask);
            if (r > 0) seconds = std::min(seconds, t);
        }
        rtcReleaseScene(scene);
        std::printf("%-30s %5zu primitives (depth %2zu): build %7.2f ms, trace %6.3f s (%4.1f%% hit)", c.label,
                    solid.primitives().size(), solid.depth(), 1e3 * g.buildSeconds, seconds,
                    100.0 * double(hits) / (double(kWidth) * kHeight));
        if (povray) {
            const double pov = povrayTraceSeconds(g, camera, kWidth, kHeight, folder);
            if (pov > 0.0) std::printf(", povray %6.3f s, engine_vs_povray=%.3f", pov, seconds / pov);
            else std::printf(", povray failed (see %s)", (folder / "povray.log").c_str());
        }
        std::printf("\n");
        std::fflush(stdout);
    }
}

}  // namespace

int main(int argc, char** argv) {
    const Options options = parseArguments(argc, argv);
    const std::string root = ENGINE_SOURCE_DIR;
    RTCDevice device = rtcNewDevice("threads=0");
    std::printf("image %dx%d, pixel-centre rays, best of %d\n", options.width, options.height, options.repeats);
    struct Case {
        std::string label;
        std::shared_ptr<const csg::CsgShape> shape;
        bool sphere;  // the native side: Embree's sphere (a one-ball solid), else the tessellation
    };
    std::vector<Case> cases;
    {
        auto ball = std::make_shared<csg::Solid>();
        ball->finalize(ball->addLeaf(csg::Primitive::sphere(1.0), translation({0.25, -0.5, 0.75})));
        csg::ParsedSolid parsed;
        parsed.solid = ball;
        parsed.materials = {nullptr};
        parsed.materialNames = {""};
        cases.push_back({"ball", std::make_shared<csg::CsgShape>(std::move(parsed)), true});
    }
    const std::pair<const char*, std::string> scenes[] = {{"notes_tree", root + "/scenes/csg-notes.json"},
                                                         {"part", root + "/scenes/csg-machined-part.json"}};
    for (const auto& [geometry, scene] : scenes) {
        std::shared_ptr<const csg::CsgShape> shape;
        for (csg::NamedSolid& named : csg::loadSceneSolids(scene))
            if (named.name == geometry) shape = std::make_shared<csg::CsgShape>(std::move(named.parsed));
        if (!shape) {
            std::fprintf(stderr, "csg_bench: no geometry %s in %s\n", geometry, scene.c_str());
            return 1;
        }
        cases.push_back({std::string(geometry) == "part" ? "machined part" : "notes tree", shape, false});
    }
    for (const Case& c : cases) {
        const csg::Solid& solid = c.shape->solid();
        const Camera camera = framing(solid.bounds());
        const glm::vec3 light = camera.eye + glm::vec3(0.0f, float(solid.bounds().diagonal()), 0.0f);
        RTCScene csgSide = csgScene(device, *c.shape);
        std::string native;
        RTCScene nativeSide;
        if (c.sphere) {
            const csg::Solid::Leaf& ball = solid.primitives()[0];
            nativeSide = sphereScene(device, ball.solidFromLocal.translation, ball.primitive.radius);
            native = "embree sphere";
        } else {
            const engine::TriangleMesh mesh = csg::tessellate(solid, 1e-4 * solid.bounds().diagonal());
            nativeSide = meshScene(device, mesh);
            native = "mesh of " + std::to_string(mesh.triangleCount()) + " triangles";
        }
        for (const bool shadows : {false, true}) {
            double csgSeconds = 1e30, nativeSeconds = 1e30;
            std::size_t csgHits = 0, nativeHits = 0;
            std::vector<std::uint8_t> csgMask, nativeMask;
            for (int r = 0; r <= options.repeats; ++r) {  // the first round warms up
                const double a = trace(csgSide, camera, options, shadows, light, csgHits, csgMask);
                const double b = trace(nativeSide, camera, options, shadows, light, nativeHits, nativeMask);
                if (r == 0) continue;
                csgSeconds = std::min(csgSeconds, a);
                nativeSeconds = std::min(nativeSeconds, b);
            }
            std::size_t differing = 0;
            for (std::size_t i = 0; i < csgMask.size(); ++i) differing += csgMask[i] != nativeMask[i];
            const double pixels = double(options.width) * options.height;
            const double csgRays = (pixels + (shadows ? double(csgHits) : 0.0)) / csgSeconds;
            const double nativeRays = (pixels + (shadows ? double(nativeHits) : 0.0)) / nativeSeconds;
            std::printf("%-13s %2zu primitives, %-7s: csg %6.2f Mrays/s (%4.1f%% hit), %s %6.2f Mrays/s (%4.1f%% hit), "
                        "%zu pixels hit by one only, csg_vs_native_ratio=%.3f\n",
                        c.label.c_str(), solid.primitives().size(), shadows ? "shadow" : "primary", csgRays * 1e-6,
                        100.0 * double(csgHits) / pixels, native.c_str(), nativeRays * 1e-6,
                        100.0 * double(nativeHits) / pixels, differing, csgRays / nativeRays);
            std::fflush(stdout);
        }
        rtcReleaseScene(csgSide);
        rtcReleaseScene(nativeSide);
    }
    scalingCases(device, options);
    rtcReleaseDevice(device);
    return 0;
}
