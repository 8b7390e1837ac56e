// The Subdivider made with OpenSubdiv's Far layer: a TopologyRefiner from the cage, uniform
// refinement, the stencil table of the last level (copied into the Subdivider's own arrays, with
// the cage's source indices folded into its control indices), for the limit surface composed with
// the limit masks of the last level's vertices, and the refined quads, uvs and face materials as
// a triangle mesh.

#include "cage_checks.h"

#include <subdivision/subdivision.h>

#include <engine/error.h>

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>

#include <algorithm>
#include <memory>
#include <unordered_map>

namespace subdivision {

const bool kAvailable = true;

namespace {

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

// A uv as the PrimvarRefiner interpolates it.
struct FaceVaryingUv {
    glm::vec2 uv{0.0f};
    void Clear() { uv = glm::vec2(0.0f); }
    void AddWithWeight(const FaceVaryingUv& source, float weight) { uv += weight * source.uv; }
};

// A weighted sum of last-level vertices: the primvar through which PrimvarRefiner::Limit() hands
// out its position and tangent masks.
struct LastLevelMask {
    std::vector<std::pair<std::uint32_t, float>> terms;
    void Clear() { terms.clear(); }
    void AddWithWeight(const LastLevelMask& source, float weight) {
        for (const auto& [vertex, w] : source.terms) {
            const std::uint32_t index = vertex;  // Clang 14 cannot capture a structured binding
            const auto same = std::find_if(terms.begin(), terms.end(), [index](const auto& term) { return term.first == index; });
            if (same != terms.end()) same->second += weight * w;
            else terms.emplace_back(vertex, weight * w);
        }
    }
};

template <class T>
std::vector<int> asInts(const std::vector<T>& values) {
    return std::vector<int>(values.begin(), values.end());
}

std::unique_ptr<Far::TopologyRefiner> createRefiner(const Cage& cage) {
    const std::vector<int> faceSizes = asInts(cage.faceSizes), faceVertices = asInts(cage.faceVertices);
    const std::vector<int> faceUvs = asInts(cage.faceUvs);
    std::vector<int> creaseVertices, cornerVertices;
    std::vector<float> creaseWeights, cornerWeights;
    for (const Crease& crease : cage.creases) {
        creaseVertices.insert(creaseVertices.end(), {int(crease.a), int(crease.b)});
        creaseWeights.push_back(std::min(crease.sharpness, kInfinitelySharp));
    }
    for (const Corner& corner : cage.corners) {
        cornerVertices.push_back(int(corner.vertex));
        cornerWeights.push_back(std::min(corner.sharpness, kInfinitelySharp));
    }
    Far::TopologyDescriptor descriptor;
    descriptor.numVertices = int(cage.positions.size());
    descriptor.numFaces = int(cage.faceCount());
    descriptor.numVertsPerFace = faceSizes.data();
    descriptor.vertIndicesPerFace = faceVertices.data();
    descriptor.numCreases = int(cage.creases.size());
    descriptor.creaseVertexIndexPairs = creaseVertices.data();
    descriptor.creaseWeights = creaseWeights.data();
    descriptor.numCorners = int(cage.corners.size());
    descriptor.cornerVertexIndices = cornerVertices.data();
    descriptor.cornerWeights = cornerWeights.data();
    Far::TopologyDescriptor::FVarChannel uvChannel;
    if (!cage.faceUvs.empty()) {
        uvChannel.numValues = int(cage.uvs.size());
        uvChannel.valueIndices = faceUvs.data();
        descriptor.numFVarChannels = 1;
        descriptor.fvarChannels = &uvChannel;
    }
    // Boundary edges stay sharp (the surface reaches its open boundary), their corners smooth;
    // uvs are smooth but at their own boundaries' corners, as most modelling tools do.
    Sdc::Options options;
    options.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    options.SetFVarLinearInterpolation(Sdc::Options::FVAR_LINEAR_CORNERS_ONLY);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    std::unique_ptr<Far::TopologyRefiner> refiner(
        Factory::Create(descriptor, Factory::Options(Sdc::SCHEME_CATMARK, options)));
    if (!refiner) throw engine::Error("subdivision: OpenSubdiv cannot make a topology of the cage");
    return refiner;
}

}  // namespace

Subdivider::Subdivider(const Cage& cage, int level, Surface surface) {
    validateCage(cage, level, surface);
    const std::unique_ptr<Far::TopologyRefiner> refiner = createRefiner(cage);
    Far::TopologyRefiner::UniformOptions refineOptions(level);
    refineOptions.fullTopologyInLastLevel = surface == Surface::Limit;  // PrimvarRefiner::Limit needs it
    refiner->RefineUniform(refineOptions);

    // The float factory itself: Far::StencilTableFactory::Create downcasts the table it makes
    // to a derived class it is not (undefined behaviour, which UBSan reports).
    using StencilFactory = Far::StencilTableFactoryReal<float>;
    StencilFactory::Options stencilOptions;
    stencilOptions.generateIntermediateLevels = false;  // the last level's vertices only
    stencilOptions.generateOffsets = true;
    const std::unique_ptr<const Far::StencilTableReal<float>> stencils(StencilFactory::Create(*refiner, stencilOptions));
    const int refined = stencils->GetNumStencils();
    positions_.offsets.reserve(std::size_t(refined) + 1);
    positions_.sources.reserve(stencils->GetControlIndices().size());
    positions_.weights.reserve(stencils->GetWeights().size());
    for (int v = 0; v < refined; ++v) {
        const Far::StencilReal<float> stencil = stencils->GetStencil(v);
        for (int k = 0; k < stencil.GetSize(); ++k) {
            const auto control = std::uint32_t(stencil.GetVertexIndices()[k]);
            positions_.sources.push_back(cage.sourceVertex.empty() ? control : cage.sourceVertex[control]);
            positions_.weights.push_back(stencil.GetWeights()[k]);
        }
        positions_.offsets.push_back(std::uint32_t(positions_.sources.size()));
    }
    inputSize_ = cage.positions.size();
    if (!cage.sourceVertex.empty()) inputSize_ = std::size_t(*std::max_element(cage.sourceVertex.begin(), cage.sourceVertex.end())) + 1;

    if (surface == Surface::Limit) {
        // The limit masks over the last level's vertices, composed with their stencils into
        // stencils over the input.
        std::vector<LastLevelMask> last(static_cast<std::size_t>(refined)), position(last.size()), du(last.size()), dv(last.size());
        for (std::size_t v = 0; v < last.size(); ++v) last[v].terms = {{std::uint32_t(v), 1.0f}};
        Far::PrimvarRefiner(*refiner).Limit(last, position, du, dv);
        std::vector<float> sum(inputSize_, 0.0f);
        std::vector<bool> used(inputSize_, false);
        std::vector<std::uint32_t> touched;
        const auto compose = [&](const std::vector<LastLevelMask>& masks) {
            Stencils composed;
            for (const LastLevelMask& mask : masks) {
                for (const auto& [vertex, weight] : mask.terms)
                    for (std::uint32_t k = positions_.offsets[vertex]; k < positions_.offsets[vertex + 1]; ++k) {
                        const std::uint32_t source = positions_.sources[k];
                        if (!used[source]) touched.push_back(source);
                        used[source] = true;
                        sum[source] += weight * positions_.weights[k];
                    }
                std::sort(touched.begin(), touched.end());
                for (const std::uint32_t source : touched) {
                    if (sum[source] != 0.0f) {
                        composed.sources.push_back(source);
                        composed.weights.push_back(sum[source]);
                    }
                    sum[source] = 0.0f;
                    used[source] = false;
                }
                touched.clear();
                composed.offsets.push_back(std::uint32_t(composed.sources.size()));
            }
            return composed;
        };
        tangentsU_ = compose(du);
        tangentsV_ = compose(dv);
        positions_ = compose(position);
    }

    // The refined quads, and the cage face each comes from (for its material).
    const Far::TopologyLevel& last = refiner->GetLevel(level);
    const int quadCount = last.GetNumFaces();
    quads_.reserve(std::size_t(quadCount) * 4);
    std::vector<std::uint32_t> cageFace(static_cast<std::size_t>(quadCount));
    for (int q = 0; q < quadCount; ++q) {
        const Far::ConstIndexArray vertices = last.GetFaceVertices(q);
        if (vertices.size() != 4) throw engine::Error("subdivision: OpenSubdiv refined a face into a non-quad");
        for (int k = 0; k < 4; ++k) quads_.push_back(std::uint32_t(vertices[k]));
        int face = q;
        for (int l = level; l > 0; --l) face = refiner->GetLevel(l).GetFaceParentFace(face);
        cageFace[std::size_t(q)] = std::uint32_t(face);
    }

    // Output vertices: the refined vertices, then a copy of a refined vertex for each further uv
    // it has on a face-varying seam.
    std::vector<std::uint32_t> output(quads_);
    if (!cage.faceUvs.empty()) {
        std::vector<FaceVaryingUv> uvs(cage.uvs.size());
        for (std::size_t i = 0; i < uvs.size(); ++i) uvs[i].uv = cage.uvs[i];
        const Far::PrimvarRefiner primvars(*refiner);
        for (int l = 1; l <= level; ++l) {
            std::vector<FaceVaryingUv> finer(static_cast<std::size_t>(refiner->GetLevel(l).GetNumFVarValues()));
            const FaceVaryingUv* source = uvs.data();
            FaceVaryingUv* destination = finer.data();
            primvars.InterpolateFaceVarying(l, source, destination);
            uvs = std::move(finer);
        }
        constexpr std::uint32_t kUnset = UINT32_MAX;
        std::vector<std::uint32_t> uvOfVertex(static_cast<std::size_t>(refined), kUnset);
        std::unordered_map<std::uint64_t, std::uint32_t> copyOf;  // (vertex, uv value) -> output vertex
        rest_.uvs.resize(std::size_t(refined));
        for (int q = 0; q < quadCount; ++q) {
            const Far::ConstIndexArray values = last.GetFaceFVarValues(q);
            for (int k = 0; k < 4; ++k) {
                const std::uint32_t vertex = quads_[std::size_t(4 * q + k)], value = std::uint32_t(values[k]);
                if (uvOfVertex[vertex] == kUnset) {
                    uvOfVertex[vertex] = value;
                    rest_.uvs[vertex] = uvs[value].uv;
                } else if (uvOfVertex[vertex] != value) {
                    const auto [it, inserted] = copyOf.try_emplace((std::uint64_t(vertex) << 32) | value,
                                                                   std::uint32_t(refined + seamCopies_.size()));
                    if (inserted) {
                        seamCopies_.push_back(vertex);
                        rest_.uvs.push_back(uvs[value].uv);
                    }
                    output[std::size_t(4 * q + k)] = it->second;
                }
            }
        }
    }

    const std::size_t vertexCount = std::size_t(refined) + seamCopies_.size();
    rest_.positions.resize(vertexCount);
    rest_.normals.resize(vertexCount);
    rest_.indices.reserve(std::size_t(quadCount) * 6);
    for (std::size_t q = 0; q < std::size_t(quadCount); ++q) {
        const std::uint32_t* quad = &output[4 * q];
        rest_.indices.insert(rest_.indices.end(), {quad[0], quad[1], quad[2], quad[0], quad[2], quad[3]});
        if (!cage.faceMaterials.empty()) rest_.faceMaterials.insert(rest_.faceMaterials.end(), 2, cage.faceMaterials[cageFace[q]]);
    }
    std::vector<glm::vec3> input(inputSize_, glm::vec3(0.0f));
    for (std::size_t v = 0; v < cage.positions.size(); ++v)
        input[cage.sourceVertex.empty() ? v : cage.sourceVertex[v]] = cage.positions[v];
    evaluate(input, rest_);
}

}  // namespace subdivision
