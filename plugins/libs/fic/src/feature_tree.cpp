#include "feature_tree.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace fic {

bool normalisedFeature(const float* block, int n, int stride, float minimumNorm, Feature& feature) {
    const int cell = n / kFeatureSide;
    const float cellArea = float(cell * cell);
    float mean = 0.0f;
    for (int cy = 0; cy < kFeatureSide; ++cy)
        for (int cx = 0; cx < kFeatureSide; ++cx) {
            float sum = 0.0f;
            const float* p = block + std::ptrdiff_t(cy * cell) * stride + cx * cell;
            for (int y = 0; y < cell; ++y, p += stride)
                for (int x = 0; x < cell; ++x) sum += p[x];
            const float v = sum / cellArea;
            feature[std::size_t(cy * kFeatureSide + cx)] = v;
            mean += v;
        }
    mean /= float(kFeatureSize);
    float norm = 0.0f;
    for (float& v : feature) {
        v -= mean;
        norm += v * v;
    }
    norm = std::sqrt(norm);
    if (norm < minimumNorm) return false;
    for (float& v : feature) v /= norm;
    return true;
}

FeatureTree::FeatureTree(std::vector<Point> points) : points_(std::move(points)) {
    nodes_.reserve(points_.size() / kLeafSize * 2 + 1);
    if (!points_.empty()) build(0, int(points_.size()));
}

int FeatureTree::build(int begin, int end) {
    const int index = int(nodes_.size());
    nodes_.push_back({-1, 0.0f, begin, end, -1, -1});
    if (end - begin <= kLeafSize) return index;
    // Split at the median of the dimension with the widest spread, judged from at most
    // kSpreadSamples points (the spread of a sample is as good a guide, and much cheaper).
    constexpr int kSpreadSamples = 64;
    const int stride = std::max(1, (end - begin) / kSpreadSamples);
    int dimension = 0;
    float widest = -1.0f;
    for (int d = 0; d < kFeatureSize; ++d) {
        float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
        for (int i = begin; i < end; i += stride) {
            const float v = points_[std::size_t(i)].feature[std::size_t(d)];
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
        if (hi - lo > widest) widest = hi - lo, dimension = d;
    }
    const int middle = begin + (end - begin) / 2;
    std::nth_element(points_.begin() + begin, points_.begin() + middle, points_.begin() + end,
                     [dimension](const Point& a, const Point& b) {
                         return a.feature[std::size_t(dimension)] < b.feature[std::size_t(dimension)];
                     });
    const float split = points_[std::size_t(middle)].feature[std::size_t(dimension)];
    const int left = build(begin, middle);
    const int right = build(middle, end);
    nodes_[std::size_t(index)] = {dimension, split, begin, end, left, right};
    return index;
}

namespace {

// The k best so far, sorted by distance.
struct Best {
    static constexpr int kMax = 16;
    int k;
    int size = 0;
    float distance[kMax];
    std::uint32_t id[kMax];

    float worst() const { return size < k ? std::numeric_limits<float>::max() : distance[size - 1]; }
    void offer(float d, std::uint32_t i) {
        if (d >= worst()) return;
        int slot = size < k ? size++ : size - 1;
        while (slot > 0 && distance[slot - 1] > d) {
            distance[slot] = distance[slot - 1];
            id[slot] = id[slot - 1];
            --slot;
        }
        distance[slot] = d;
        id[slot] = i;
    }
};

}  // namespace

void FeatureTree::nearest(const Feature& query, int k, int maxLeaves, std::vector<std::uint32_t>& ids) const {
    if (nodes_.empty()) return;
    Best best{std::clamp(k, 1, Best::kMax)};
    // Best bin first (Beis and Lowe, CVPR 1997): descend to the query's leaf, then go on
    // from the untried branch whose splitting plane is nearest, until maxLeaves leaves are
    // searched or no branch can hold anything nearer than the k-th best.
    struct Branch {
        float planeDistance;
        int node;
        bool operator<(const Branch& other) const { return planeDistance > other.planeDistance; }  // min-heap
    };
    constexpr int kMaxBranches = 512;
    Branch heap[kMaxBranches];
    int branches = 0;
    heap[branches++] = {0.0f, 0};
    int leavesLeft = maxLeaves;
    while (branches > 0 && leavesLeft > 0) {
        std::pop_heap(heap, heap + branches);
        const Branch b = heap[--branches];
        if (b.planeDistance >= best.worst()) break;
        const Node* node = &nodes_[std::size_t(b.node)];
        while (node->dimension >= 0) {
            const float diff = query[std::size_t(node->dimension)] - node->split;
            const int nearChild = diff < 0.0f ? node->left : node->right;
            const int farChild = diff < 0.0f ? node->right : node->left;
            const float planeDistance = std::max(b.planeDistance, diff * diff);
            if (branches < kMaxBranches && planeDistance < best.worst()) {
                heap[branches++] = {planeDistance, farChild};
                std::push_heap(heap, heap + branches);
            }
            node = &nodes_[std::size_t(nearChild)];
        }
        for (int i = node->begin; i < node->end; ++i) {
            const Point& point = points_[std::size_t(i)];
            float d = 0.0f;
            for (int c = 0; c < kFeatureSize; ++c) {
                const float t = query[std::size_t(c)] - point.feature[std::size_t(c)];
                d += t * t;
            }
            best.offer(d, point.id);
        }
        --leavesLeft;
    }
    ids.insert(ids.end(), best.id, best.id + best.size);
}

}  // namespace fic
