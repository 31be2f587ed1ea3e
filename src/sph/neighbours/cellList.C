#include "cellList.H"
#include "error.H"

#include <algorithm>
#include <cmath>
#include <omp.h>

namespace sph
{

cellList::cellList(const domainBox& box, scalar R, int dim)
    : dim_(dim), box_(box), R_(R)
{
    for (int d = 0; d < 3; ++d)
    {
        if (d >= dim)
        {
            n_[d] = 1; size_[d] = 1; invSize_[d] = 0; lo_[d] = 0;
            continue;
        }
        const scalar L = box.max[d] - box.min[d];
        if (!(L > 0)) fatalError(msg() << "domain has zero or negative extent in direction " << d);
        if (box.periodic[d] && L < R)
            fatalError(msg() << "periodic length " << L << " in direction " << "xyz"[d]
                       << " is shorter than the kernel support " << R
                       << ": enlarge the domain or reduce h");
        const int nIn = std::max(1, int(std::floor(L/(R/cellsPerSupport))));
        size_[d] = L/nIn;
        invSize_[d] = 1/size_[d];
        n_[d] = nIn + 2*cellsPerSupport;
        lo_[d] = box.min[d] - cellsPerSupport*size_[d];
    }
}

void cellList::countingSort(const std::vector<std::int64_t>& cellOf, std::size_t n,
                            std::vector<std::uint32_t>& cellStart, std::vector<std::uint32_t>& order)
{
    const std::int64_t nc = nCells();
    cellStart.assign(nc + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++cellStart[cellOf[i] + 1];
    for (std::int64_t c = 0; c < nc; ++c) cellStart[c + 1] += cellStart[c];
    countTmp_.assign(cellStart.begin(), cellStart.end() - 1);
    order.resize(n);
    for (std::size_t i = 0; i < n; ++i) order[countTmp_[cellOf[i]]++] = std::uint32_t(i);
}

void cellList::sortOwned(particleFields& P)
{
    P.truncateToOwned();
    nOwned_ = P.nOwned;
    ghostSource_.clear();
    ghostShift_.clear();
    // predicted positions may lie just outside a periodic face: bring them in, so
    // that the ghosts (made for particles within R of a face) see them
    for (int d = 0; d < dim_; ++d)
    {
        if (!box_.periodic[d]) continue;
        std::vector<scalar>& v = d == 0 ? P.xp : (d == 1 ? P.yp : P.zp);
        const scalar lo = box_.min[d], hi = box_.max[d], L = hi - lo;
        for (std::size_t i = 0; i < nOwned_; ++i)
        {
            if (v[i] < lo) v[i] += L;
            else if (v[i] >= hi) v[i] -= L;
        }
    }
    std::vector<std::int64_t> cellOf(nOwned_);
    #pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nOwned_; ++i) cellOf[i] = cellIndex(P.xp[i], P.yp[i], P.zp[i]);
    std::vector<std::uint32_t> order;
    countingSort(cellOf, nOwned_, ownedStart_, order);
    P.permute(order);
    ghostStart_.assign(nCells() + 1, 0);
    fluidPrefix_.assign(nOwned_ + 1, 0);
    for (std::size_t i = 0; i < nOwned_; ++i)
        fluidPrefix_[i + 1] = fluidPrefix_[i] + (P.kind[i] != std::int32_t(particleKind::wall));
    fluidPrefix_.resize(nOwned_ + 1);
}

void cellList::indexGhostFluid(const particleFields& P)
{
    fluidPrefix_.resize(nOwned_ + 1);
    for (std::size_t i = nOwned_; i < P.size(); ++i)
        fluidPrefix_.push_back(fluidPrefix_.back() + (P.kind[i] != std::int32_t(particleKind::wall)));
}

std::size_t cellList::makePeriodicGhosts(particleFields& P)
{
    nOwned_ = P.nOwned;
    ghostSource_.clear();
    ghostShift_.clear();
    bool any = false;
    for (int d = 0; d < dim_; ++d) any = any || box_.periodic[d];
    if (!any) { ghostStart_.assign(nCells() + 1, 0); indexGhostFluid(P); return 0; }

    const Vec3 L = box_.length();
    for (std::size_t i = 0; i < nOwned_; ++i)
    {
        const scalar pos[3] = {P.xp[i], P.yp[i], P.zp[i]};
        // per direction: the possible shifts (0 always; +L near the low face, -L near
        // the high face; both when the period is shorter than 2R)
        scalar shifts[3][3];
        int ns[3] = {1, 1, 1};
        for (int d = 0; d < 3; ++d)
        {
            shifts[d][0] = 0;
            if (d >= dim_ || !box_.periodic[d]) continue;
            if (pos[d] - box_.min[d] < R_) shifts[d][ns[d]++] = L[d];
            if (box_.max[d] - pos[d] < R_) shifts[d][ns[d]++] = -L[d];
        }
        for (int a = 0; a < ns[0]; ++a)
            for (int b = 0; b < ns[1]; ++b)
                for (int c = 0; c < ns[2]; ++c)
                {
                    if (a == 0 && b == 0 && c == 0) continue;
                    ghostSource_.push_back(std::uint32_t(i));
                    ghostShift_.push_back(Vec3(shifts[0][a], shifts[1][b], shifts[2][c]));
                }
    }
    // order the ghosts by cell
    const std::size_t ng = ghostSource_.size();
    std::vector<std::int64_t> cellOf(ng);
    for (std::size_t g = 0; g < ng; ++g)
    {
        const std::uint32_t s = ghostSource_[g];
        const Vec3& sh = ghostShift_[g];
        cellOf[g] = cellIndex(P.xp[s] + sh.x, P.yp[s] + sh.y, P.zp[s] + sh.z);
    }
    std::vector<std::uint32_t> order;
    countingSort(cellOf, ng, ghostStart_, order);
    std::vector<std::uint32_t> src(ng);
    std::vector<Vec3> shift(ng);
    for (std::size_t g = 0; g < ng; ++g) { src[g] = ghostSource_[order[g]]; shift[g] = ghostShift_[order[g]]; }
    ghostSource_.swap(src);
    ghostShift_.swap(shift);

    P.reserve(nOwned_ + ng);
    for (std::size_t g = 0; g < ng; ++g) P.appendCopy(ghostSource_[g]);
    updateGhostPositions(P);
    indexGhostFluid(P);
    return ng;
}

void cellList::updateGhostPositions(particleFields& P) const
{
    for (std::size_t g = 0; g < ghostSource_.size(); ++g)
    {
        const std::uint32_t s = ghostSource_[g];
        const std::size_t i = nOwned_ + g;
        P.xp[i] = P.xp[s] + ghostShift_[g].x;
        P.yp[i] = P.yp[s] + ghostShift_[g].y;
        P.zp[i] = P.zp[s] + ghostShift_[g].z;
        P.x[i] = P.xp[i]; P.y[i] = P.yp[i]; P.z[i] = P.zp[i];
    }
}

void cellList::buildNeighbourLists(const particleFields& P)
{
    buildNeighbourLists(P, [](std::size_t) { return 0; },
                        [](int&, std::size_t, const scalar*, scalar* v, std::size_t m)
                        { std::fill(v, v + m, scalar(0)); },
                        [](std::size_t, int) {});
}

std::size_t cellList::bytes() const
{
    std::size_t b = (ownedStart_.capacity() + ghostStart_.capacity() + start_.capacity() + nbr_.capacity()
                     + 2*val_.capacity() + nFluid_.capacity()
                     + ghostSource_.capacity())*sizeof(std::uint32_t) + ghostShift_.capacity()*sizeof(Vec3);
    for (const auto& t : threadBuf_) b += t.capacity()*sizeof(std::uint32_t);
    for (const auto& t : threadVal_) b += t.capacity()*sizeof(scalar);
    return b;
}

} // namespace sph
