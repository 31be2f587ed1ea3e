/*---------------------------------------------------------------------------*\
  sph4foam: point location in an OpenFOAM polyMesh (see cellLocator.H)
\*---------------------------------------------------------------------------*/
#include "cellLocator.H"

#include "error.H"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sph
{
namespace foam
{

namespace
{

inline scalar det3(const Vec3& a, const Vec3& b, const Vec3& c)
{
    return a.x * (b.y * c.z - b.z * c.y) - a.y * (b.x * c.z - b.z * c.x) + a.z * (b.x * c.y - b.y * c.x);
}

} // namespace

cellLocator::cellLocator(const polyMesh& mesh)
:
    mesh_(mesh)
{
    const label nc = mesh.nCells();
    if (nc >= label(std::numeric_limits<std::int32_t>::max()))
    {
        fatalError(msg() << "The mesh has " << nc << " cells; the cell locator holds at most 2^31.",
                   "sph::foam::cellLocator");
    }
    const auto& P = mesh.points();
    const auto& fo = mesh.faceOffsets();
    const auto& fl = mesh.faceLabels();
    const auto& co = mesh.cellOffsets();
    const auto& cf = mesh.cellFaces();
    cellLo_.resize(std::size_t(nc));
    cellHi_.resize(std::size_t(nc));
    constexpr scalar big = std::numeric_limits<scalar>::max();
    #pragma omp parallel for schedule(static)
    for (label c = 0; c < nc; ++c)
    {
        Vec3 lo(big, big, big), hi(-big, -big, -big);
        for (label k = co[c]; k < co[c + 1]; ++k)
        {
            const label f = cf[k];
            for (label i = fo[f]; i < fo[f + 1]; ++i)
            {
                const Vec3& p = P[fl[i]];
                for (int d = 0; d < 3; ++d)
                {
                    lo[d] = std::min(lo[d], p[d]);
                    hi[d] = std::max(hi[d], p[d]);
                }
            }
        }
        // a little slack so that points on a face are found by rounding-safe tests
        const Vec3 pad = 1e-9 * (hi - lo) + Vec3(1e-300, 1e-300, 1e-300);
        cellLo_[c] = lo - pad;
        cellHi_[c] = hi + pad;
    }
    lo_ = Vec3(big, big, big);
    hi_ = Vec3(-big, -big, -big);
    for (label c = 0; c < nc; ++c)
    {
        for (int d = 0; d < 3; ++d)
        {
            lo_[d] = std::min(lo_[d], cellLo_[c][d]);
            hi_[d] = std::max(hi_[d], cellHi_[c][d]);
        }
    }
    if (nc == 0) return;

    // bins of about the mean cell size; a thin direction gets one bin
    const Vec3 ext = hi_ - lo_;
    scalar vol = 0;
    for (scalar v : mesh.cellVolumes()) vol += std::abs(v);
    const scalar h = std::max(std::cbrt(vol / scalar(nc)), 1e-300);
    std::int64_t total = 1;
    for (int d = 0; d < 3; ++d)
    {
        n_[d] = std::clamp<std::int64_t>(std::int64_t(std::ceil(ext[d] / h)), 1, 4096);
        total *= n_[d];
    }
    while (total > 8 * nc + 64)
    {
        for (int d = 0; d < 3; ++d) n_[d] = std::max<std::int64_t>(1, n_[d] / 2);
        total = n_[0] * n_[1] * n_[2];
    }
    for (int d = 0; d < 3; ++d) inv_[d] = ext[d] > 0 ? scalar(n_[d]) / ext[d] : 0;

    const auto range = [&](label c, std::int64_t b0[3], std::int64_t b1[3]) {
        for (int d = 0; d < 3; ++d)
        {
            b0[d] = std::clamp<std::int64_t>(std::int64_t((cellLo_[c][d] - lo_[d]) * inv_[d]), 0, n_[d] - 1);
            b1[d] = std::clamp<std::int64_t>(std::int64_t((cellHi_[c][d] - lo_[d]) * inv_[d]), 0, n_[d] - 1);
        }
    };
    binOffsets_.assign(std::size_t(total) + 1, 0);
    std::int64_t b0[3], b1[3];
    for (label c = 0; c < nc; ++c)
    {
        range(c, b0, b1);
        for (std::int64_t k = b0[2]; k <= b1[2]; ++k)
            for (std::int64_t j = b0[1]; j <= b1[1]; ++j)
                for (std::int64_t i = b0[0]; i <= b1[0]; ++i)
                    ++binOffsets_[std::size_t((k * n_[1] + j) * n_[0] + i) + 1];
    }
    for (std::size_t b = 0; b < std::size_t(total); ++b) binOffsets_[b + 1] += binOffsets_[b];
    binCells_.resize(std::size_t(binOffsets_.back()));
    std::vector<std::int64_t> fill(binOffsets_.begin(), binOffsets_.end() - 1);
    for (label c = 0; c < nc; ++c)   // ascending cell order within each bin
    {
        range(c, b0, b1);
        for (std::int64_t k = b0[2]; k <= b1[2]; ++k)
            for (std::int64_t j = b0[1]; j <= b1[1]; ++j)
                for (std::int64_t i = b0[0]; i <= b1[0]; ++i)
                    binCells_[std::size_t(fill[std::size_t((k * n_[1] + j) * n_[0] + i)]++)] = std::int32_t(c);
    }
}

bool cellLocator::inCell(const Vec3& p, label c) const
{
    const auto& P = mesh_.points();
    const auto& fo = mesh_.faceOffsets();
    const auto& fl = mesh_.faceLabels();
    const auto& cf = mesh_.cellFaces();
    const auto& fc = mesh_.faceCentres();
    const Vec3 cc = mesh_.cellCentres()[c];
    const Vec3 q = p - cc;
    constexpr scalar tol = 1e-10;
    for (label k = mesh_.cellOffsets()[c]; k < mesh_.cellOffsets()[c + 1]; ++k)
    {
        const label f = cf[k];
        const Vec3 e = fc[f] - cc;
        const label b = fo[f], n = fo[f + 1] - b;
        // barycentric coordinates of q in the tets (0, e, a_i, a_i+1): the plane
        // through 0, e, a_i is shared by two tets, so its det is computed once
        Vec3 a = P[fl[b]] - cc;
        scalar s = det3(e, a, q);
        for (label i = 0; i < n; ++i)
        {
            const Vec3 an = P[fl[b + (i + 1 == n ? 0 : i + 1)]] - cc;
            const scalar sn = det3(e, an, q);
            const scalar d = det3(e, a, an);
            if (d != 0)
            {
                const scalar l3 = s / d, l2 = -sn / d;
                if (l3 >= -tol && l2 >= -tol)
                {
                    const scalar l1 = det3(q, a, an) / d;
                    if (l1 >= -tol && l1 + l2 + l3 <= 1 + tol) return true;
                }
            }
            a = an;
            s = sn;
        }
    }
    return false;
}

label cellLocator::findCell(const Vec3& p) const
{
    if (binCells_.empty()) return -1;
    std::int64_t b[3];
    for (int d = 0; d < 3; ++d)
    {
        if (!(p[d] >= lo_[d] && p[d] <= hi_[d])) return -1;    // also NaN
        b[d] = std::min<std::int64_t>(std::int64_t((p[d] - lo_[d]) * inv_[d]), n_[d] - 1);
    }
    const std::size_t bin = std::size_t((b[2] * n_[1] + b[1]) * n_[0] + b[0]);
    for (std::int64_t k = binOffsets_[bin]; k < binOffsets_[bin + 1]; ++k)
    {
        const label c = binCells_[std::size_t(k)];
        const Vec3& lo = cellLo_[c];
        const Vec3& hi = cellHi_[c];
        if (p.x < lo.x || p.y < lo.y || p.z < lo.z || p.x > hi.x || p.y > hi.y || p.z > hi.z) continue;
        if (inCell(p, c)) return c;
    }
    return -1;
}

std::vector<label> cellLocator::findCells(const std::vector<Vec3>& pts) const
{
    std::vector<label> cells(pts.size(), -1);
    if (binCells_.empty()) return cells;
    // visit the points bin by bin (a counting sort): neighbouring queries then
    // touch the same cells, faces and points, which is several times faster
    // than random order on a large mesh
    const std::size_t nBins = binOffsets_.size() - 1;
    std::vector<std::int64_t> bin(pts.size());
    std::vector<std::int64_t> start(nBins + 2, 0);
    for (std::size_t i = 0; i < pts.size(); ++i)
    {
        const Vec3& p = pts[i];
        std::int64_t b[3];
        bool in = true;
        for (int d = 0; d < 3; ++d)
        {
            in = in && p[d] >= lo_[d] && p[d] <= hi_[d];
            b[d] = in ? std::min<std::int64_t>(std::int64_t((p[d] - lo_[d]) * inv_[d]), n_[d] - 1) : 0;
        }
        bin[i] = in ? (b[2] * n_[1] + b[1]) * n_[0] + b[0] : std::int64_t(nBins);
        ++start[std::size_t(bin[i]) + 1];
    }
    for (std::size_t b = 0; b + 1 < start.size(); ++b) start[b + 1] += start[b];
    std::vector<std::int64_t> order(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) order[std::size_t(start[std::size_t(bin[i])]++)] = std::int64_t(i);
    const std::int64_t n = std::int64_t(pts.size());
    #pragma omp parallel for schedule(dynamic, 4096)
    for (std::int64_t k = 0; k < n; ++k)
    {
        const std::size_t i = std::size_t(order[std::size_t(k)]);
        if (bin[i] < std::int64_t(nBins)) cells[i] = findCell(pts[i]);
    }
    return cells;
}

} // namespace foam
} // namespace sph
