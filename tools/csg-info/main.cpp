// csg-info SCENE [--resolution N] [--brep-resolution N] [--brep-tolerance T] [--adaptivity A]
//          [--export-mesh DIR] [--mesh-format obj|ply|stl] [--export-vdb DIR]
// The mass properties of every CSG solid in a scene file, as a JSON array with one object per
// solid: name, volume, centroid, inertia (3x3 about the centroid, unit density), bounds, and
// the estimated error bounds of the method (see <csg/mass.h>); and `brep`, the solid's
// boundary representation (<solid/csg_brep.h>): V, E, F, H, B, P, valid, violations, the
// method, and for the level-set method its voxel size and measured deviation, built with the
// solid's own brep_* keys unless --brep-resolution, --brep-tolerance or --adaptivity override
// them. --export-mesh
// writes each B-rep as DIR/NAME.obj (or .ply, or binary .stl), --export-vdb its level set and fog volume as
// DIR/NAME.vdb. Units are the scene's; quantities are in the solid's own (geometry) space.

#include <csg/mass.h>
#include <csg/scene_solids.h>

#include <solid/csg_brep.h>
#include <solid/csg_brep_options.h>

#include <engine/error.h>

#include <nlohmann/json.hpp>

#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

namespace {

nlohmann::json vector(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

int usage() {
    std::fprintf(stderr,
                 "usage: csg-info SCENE [--resolution N] [--brep-resolution N] [--brep-tolerance T] [--adaptivity A]\n"
                 "                [--export-mesh DIR] [--mesh-format obj|ply|stl] [--export-vdb DIR]\n");
    return 2;
}

// A solid's name as a file name: characters other than letters, digits, '-' and '_' become '_'.
std::string fileName(const std::string& name) {
    std::string out = name;
    for (char& c : out)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
    return out.empty() ? "solid" : out;
}

nlohmann::json brepEntry(const csg::Solid& solid, const std::string& name, const solid::CsgBrepOptions& options,
                         const std::string& meshDir, const std::string& meshFormat, const std::string& vdbDir) {
    nlohmann::json entry;
    try {
        const solid::CsgBrep result = solid::csgToBrep(solid, options);
        const solid::BrepReport report = solid::validate(result.brep);
        const solid::BrepCounts& c = report.counts;
        entry = {{"V", c.V}, {"E", c.E}, {"F", c.F}, {"H", c.H}, {"B", c.B}, {"P", c.P},
                 {"valid", report.valid()}, {"bodies", c.bodies}, {"cavities", c.cavities},
                 {"method", solid::brepMethodName(result.method)}, {"triangles", result.mesh.triangleCount()},
                 {"volume", solid::volume(result.brep)}};
        nlohmann::json violations = nlohmann::json::array();
        for (const solid::Violation& v : report.violations) violations.push_back({{"check", v.check}, {"message", v.message}});
        entry["violations"] = violations;
        if (result.method == solid::BrepMethod::LevelSet) entry["voxel_size"] = result.voxelSize;
        entry["deviation"] = {{"max", result.deviation.max}, {"mean", result.deviation.mean},
                              {"samples", result.deviation.samples}};
        if (!meshDir.empty()) {
            const std::filesystem::path path = std::filesystem::path(meshDir) / (fileName(name) + "." + meshFormat);
            if (meshFormat == "ply")
                solid::writePly(result.brep, path);
            else if (meshFormat == "stl")
                solid::writeStl(result.brep, path);
            else
                solid::writeObj(result.brep, path);
            entry["mesh_file"] = path.string();
        }
    } catch (const engine::Error& e) {
        entry = {{"valid", false}, {"error", e.what()}};
    }
    if (!vdbDir.empty()) {
        const std::filesystem::path path = std::filesystem::path(vdbDir) / (fileName(name) + ".vdb");
        solid::levelSetOf(solid, solid::levelSetVoxelSize(solid, options)).write(path);
        entry["vdb_file"] = path.string();
    }
    return entry;
}

}  // namespace

int main(int argc, char** argv) {
    std::string scenePath;
    int resolution = 512;
    // B-rep settings given on the command line; the rest come from each solid's scene keys.
    std::optional<int> brepResolution;
    std::optional<double> brepTolerance, brepAdaptivity;
    std::string meshDir, meshFormat = "obj", vdbDir;
    for (int i = 1; i < argc; ++i) {
        const bool hasValue = i + 1 < argc;
        if (!std::strcmp(argv[i], "--brep-resolution") && hasValue) {
            brepResolution = std::atoi(argv[++i]);
            if (*brepResolution < 4 || *brepResolution > 4000) {
                std::fprintf(stderr, "csg-info: --brep-resolution must be in [4, 4000]\n");
                return 2;
            }
        } else if (!std::strcmp(argv[i], "--brep-tolerance") && hasValue) {
            brepTolerance = std::atof(argv[++i]);
            if (!(*brepTolerance > 0.0)) {
                std::fprintf(stderr, "csg-info: --brep-tolerance must be positive\n");
                return 2;
            }
        } else if (!std::strcmp(argv[i], "--adaptivity") && hasValue) {
            brepAdaptivity = std::atof(argv[++i]);
            if (!(*brepAdaptivity >= 0.0 && *brepAdaptivity <= 1.0)) {
                std::fprintf(stderr, "csg-info: --adaptivity must be in [0, 1]\n");
                return 2;
            }
        } else if (!std::strcmp(argv[i], "--export-mesh") && hasValue) {
            meshDir = argv[++i];
        } else if (!std::strcmp(argv[i], "--mesh-format") && hasValue) {
            meshFormat = argv[++i];
            if (meshFormat != "obj" && meshFormat != "ply" && meshFormat != "stl") {
                std::fprintf(stderr, "csg-info: --mesh-format must be obj, ply or stl\n");
                return 2;
            }
        } else if (!std::strcmp(argv[i], "--export-vdb") && hasValue) {
            vdbDir = argv[++i];
        } else if (!std::strcmp(argv[i], "--resolution") && i + 1 < argc) {
            resolution = std::atoi(argv[++i]);
            if (resolution < 8 || resolution > 16384) {
                std::fprintf(stderr, "csg-info: --resolution must be in [8, 16384]\n");
                return 2;
            }
        } else if (argv[i][0] == '-' || !scenePath.empty()) {
            return usage();
        } else {
            scenePath = argv[i];
        }
    }
    if (scenePath.empty()) return usage();

    try {
        const std::vector<csg::NamedSolid> solids = csg::loadSceneSolids(scenePath);
        for (const std::string& dir : {meshDir, vdbDir})
            if (!dir.empty()) std::filesystem::create_directories(dir);
        nlohmann::json out = nlohmann::json::array();
        for (const csg::NamedSolid& named : solids) {
            const csg::Solid& solid = *named.parsed.solid;
            const csg::MassProperties mass = csg::massProperties(solid, resolution);
            nlohmann::json inertia = nlohmann::json::array();
            for (int r = 0; r < 3; ++r) inertia.push_back({mass.inertia[0][r], mass.inertia[1][r], mass.inertia[2][r]});
            nlohmann::json entry;
            entry["name"] = named.name;
            entry["volume"] = mass.volume;
            entry["centroid"] = vector(mass.centroid);
            entry["inertia"] = inertia;
            entry["bounds"] = {{"min", vector(solid.bounds().lower)}, {"max", vector(solid.bounds().upper)}};
            entry["primitives"] = solid.primitives().size();
            entry["error_estimate"] = {{"volume", mass.volumeError},
                                       {"centroid", mass.centroidError},
                                       {"inertia", mass.inertiaError},
                                       {"resolution", mass.resolution}};
            solid::CsgBrepOptions brepOptions = solid::csgBrepOptions(named.representation);
            if (brepResolution) brepOptions.resolution = *brepResolution;
            if (brepTolerance) brepOptions.tolerance = *brepTolerance;
            if (brepAdaptivity) brepOptions.adaptivity = *brepAdaptivity;
            entry["brep"] = brepEntry(solid, named.name, brepOptions, meshDir, meshFormat, vdbDir);
            out.push_back(entry);
        }
        std::cout << out.dump(2) << "\n";
        return 0;
    } catch (const engine::Error& e) {
        std::fprintf(stderr, "csg-info: %s\n", e.what());
        return 1;
    } catch (const std::filesystem::filesystem_error& e) {  // an export folder that cannot be made
        std::fprintf(stderr, "csg-info: %s\n", e.what());
        return 1;
    }
}
