#include "clusterLabelling.H"
#include "error.H"

#include <cmath>
#include <limits>

namespace sph
{

namespace
{

constexpr int keyBits = 21;                         // cells per direction < 2^21
constexpr std::int64_t keyRange = std::int64_t(1) << keyBits;

//- Fibonacci hashing: the high bits of the product mix all three cell coordinates
std::uint64_t hashKey(std::int64_t key, int shift) { return (std::uint64_t(key)*0x9E3779B97F4A7C15ull) >> shift; }

} // namespace

pointBins::pointBins(const std::vector<Vec3>& pts, scalar d, int dim, const periodicBox& box)
    : pts_(pts), d_(d), d2_(d*d), dim_(dim), box_(box), cell_(d, d, d)
{
    const std::size_t n = pts.size();
    if (n >= std::numeric_limits<std::uint32_t>::max())
        fatalError("more than 2^32 points to label on one rank: run on more ranks", "clusterLabelling");
    const scalar inf = std::numeric_limits<scalar>::infinity();
    lo_ = Vec3(inf, inf, inf);
    Vec3 hi(-inf, -inf, -inf);
    for (const Vec3& p : pts)
        for (int k = 0; k < 3; ++k) { lo_[k] = std::min(lo_[k], p[k]); hi[k] = std::max(hi[k], p[k]); }
    if (dim_ == 2) { lo_.z = 0; hi.z = 0; box_.periodic[2] = false; }
    // a periodic direction: whole cells over the period, keyed from the box's face
    for (int k = 0; k < dim_; ++k)
    {
        if (!box_.periodic[k]) continue;
        const scalar L = box_.length[k];
        if (!(2*d_ <= L))
            fatalError(msg() << "the connection distance " << d_ << " m exceeds half the periodic length " << L
                       << " m in direction " << "xyz"[k] << ": a smaller connectionDistance", "clusterLabelling");
        if (L/d_ >= scalar(keyRange - 2))
            fatalError(msg() << "the periodic length " << L << " m in direction " << k << " is more than 2^21 "
                       "connection distances (" << d_ << " m): a larger connectionDistance", "clusterLabelling");
        nPeriod_[k] = std::int64_t(std::floor(L/d_));
        cell_[k] = L/scalar(nPeriod_[k]);
        lo_[k] = box_.min[k];
        hi[k] = lo_[k];                 // no span check below: the keys wrap
        periodic_ = true;
    }
    for (int k = 0; k < 3 && n; ++k)
        if ((hi[k] - lo_[k])/d_ >= scalar(keyRange - 2))
            fatalError(msg() << "the points to label span " << hi[k] - lo_[k] << " m in direction " << k
                       << ", more than 2^21 connection distances (" << d_ << " m): a larger connectionDistance, "
                       "or fewer, closer particles", "clusterLabelling");

    // the occupied cells, numbered in order of first appearance (open addressing),
    // then a counting sort of the points by cell: linear in n
    std::uint64_t size = 16;
    shift_ = 60;
    while (size < 2*std::uint64_t(n) + 16) { size <<= 1; --shift_; }
    mask_ = size - 1;
    table_.assign(size, -1);
    std::vector<std::uint32_t> cellOf(n);
    std::vector<std::uint32_t> count;
    for (std::size_t i = 0; i < n; ++i)
    {
        const std::int64_t key = keyOf(pts[i]);
        std::uint64_t h = hashKey(key, shift_);
        while (table_[h] >= 0 && cellKey_[table_[h]] != key) h = (h + 1) & mask_;
        if (table_[h] < 0)
        {
            table_[h] = std::int64_t(cellKey_.size());
            cellKey_.push_back(key);
            count.push_back(0);
        }
        cellOf[i] = std::uint32_t(table_[h]);
        ++count[cellOf[i]];
    }
    cellStart_.assign(cellKey_.size() + 1, 0);
    for (std::size_t c = 0; c < cellKey_.size(); ++c) cellStart_[c + 1] = cellStart_[c] + count[c];
    std::vector<std::uint32_t> next(cellStart_.begin(), cellStart_.end() - 1);
    order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) order_[next[cellOf[i]]++] = std::uint32_t(i);
}

std::int64_t pointBins::keyOf(const Vec3& p, int ox, int oy, int oz) const
{
    std::int64_t i[3] = {std::int64_t(std::floor((p.x - lo_.x)/cell_.x)) + ox,
                         std::int64_t(std::floor((p.y - lo_.y)/cell_.y)) + oy,
                         dim_ == 3 ? std::int64_t(std::floor((p.z - lo_.z)/cell_.z)) + oz : 0};
    for (int k = 0; k < 3; ++k)             // around the period (a point up to a period outside too)
        if (nPeriod_[k]) i[k] = ((i[k] % nPeriod_[k]) + nPeriod_[k]) % nPeriod_[k];
    const std::int64_t ix = i[0], iy = i[1], iz = i[2];
    // a cell outside the keyed range holds no point
    if (ix < 0 || iy < 0 || iz < 0 || ix >= keyRange || iy >= keyRange || iz >= keyRange) return -1;
    return ix | (iy << keyBits) | (iz << (2*keyBits));
}

std::int64_t pointBins::findCell(std::int64_t key) const
{
    if (key < 0 || cellKey_.empty()) return -1;
    std::uint64_t h = hashKey(key, shift_);
    while (table_[h] >= 0)
    {
        if (cellKey_[table_[h]] == key) return table_[h];
        h = (h + 1) & mask_;
    }
    return -1;
}

std::vector<std::uint32_t> connectedComponents(const pointBins& bins, std::size_t n, std::uint32_t& nComponents)
{
    std::vector<std::uint32_t> parent(n);
    for (std::size_t i = 0; i < n; ++i) parent[i] = std::uint32_t(i);
    auto find = [&](std::uint32_t a)
    {
        while (parent[a] != a) { parent[a] = parent[parent[a]]; a = parent[a]; }   // path halving
        return a;
    };
    bins.forPairs([&](std::uint32_t a, std::uint32_t b)
    {
        a = find(a); b = find(b);
        if (a != b) { if (a < b) parent[b] = a; else parent[a] = b; }
    });
    // roots are the smallest index of their component: numbered in index order
    std::vector<std::uint32_t> comp(n);
    nComponents = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
        const std::uint32_t r = find(std::uint32_t(i));
        comp[i] = r == i ? nComponents++ : comp[r];
    }
    return comp;
}

std::vector<std::uint8_t> nearAny(const std::vector<Vec3>& pts, const pointBins& others)
{
    std::vector<std::uint8_t> near(pts.size(), 0);
    for (std::size_t i = 0; i < pts.size(); ++i)
        others.forNear(pts[i], [&](std::uint32_t) { near[i] = 1; });
    return near;
}

std::vector<std::uint32_t> radixSorted(const std::vector<std::uint64_t>& key, std::vector<std::uint32_t> order)
{
    std::uint64_t maxKey = 0;
    for (std::uint32_t i : order) maxKey = std::max(maxKey, key[i]);
    std::vector<std::uint32_t> tmp(order.size());
    for (int shift = 0; shift < 64 && (maxKey >> shift); shift += 11)
    {
        std::uint32_t count[2049] = {};
        for (std::uint32_t i : order) ++count[((key[i] >> shift) & 2047) + 1];
        for (int b = 0; b < 2048; ++b) count[b + 1] += count[b];
        for (std::uint32_t i : order) tmp[count[(key[i] >> shift) & 2047]++] = i;
        order.swap(tmp);
    }
    return order;
}

} // namespace sph
