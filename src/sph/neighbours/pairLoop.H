/*---------------------------------------------------------------------------*\
  sph4foam: the one pair-loop engine every pass uses.

Description
    forEachPair<D>(cells, P, loop, positions, init, pair, finish) runs, for every
    owned particle a whose kind is in loop.owners and that select(a) keeps:
        acc = init(a);
        for b in the chosen segment of a's list, in list order:
            pair(acc, a, nb, segmentTag)
        finish(a, acc);
    where nb = {b, dx, dy, dz, r2, value}: (dx, dy, dz) = r_a - r_b at the
    predicted positions (dz = 0 in 2D), value the number the list build stored
    for the pair (grad W's factor F for fluid owners, W for walls; 0 when the
    loop does not read it), and segmentTag a std::integral_constant<bool, fluid>
    telling the body at compile time which segment b is in (a list holds the
    fluid neighbours, buffers included, first, then the walls).

    Options (loopOptions):
      owners    several kinds at once (owners::fluid | owners::buffers)
      segment   fluidNeighbours, wallNeighbours or allNeighbours (fluid first)
      stored    read the stored per-pair value or not
      schedule  static, or dynamic with a chunk (particles differ in cost)
    positions: the particles' arrays (arrayPositions) or a packed neighbour
    state holding x, y, z (packedPositions), read for a and b alike.

    Each particle sums its own neighbours in a fixed order, so results do not
    depend on the number of threads or the schedule, and nothing is written to
    b: no races. The bodies are lambdas, inlined; nothing is virtual per pair.
\*---------------------------------------------------------------------------*/
#pragma once

#include "cellList.H"
#include "particleFields.H"

#include <type_traits>

namespace sph
{

//- A set of particle kinds (bit k: particleKind k)
struct ownerKinds
{
    std::uint32_t bits = 0;
    constexpr bool has(std::int32_t k) const { return (bits >> k) & 1u; }
    constexpr ownerKinds operator|(ownerKinds o) const { return {bits | o.bits}; }
    static constexpr ownerKinds of(particleKind k) { return {1u << std::uint32_t(k)}; }
};

namespace owners
{
inline constexpr ownerKinds fluid = ownerKinds::of(particleKind::fluid);
inline constexpr ownerKinds wall = ownerKinds::of(particleKind::wall);
inline constexpr ownerKinds buffers =
    ownerKinds::of(particleKind::inletBuffer) | ownerKinds::of(particleKind::outletBuffer);
inline constexpr ownerKinds notWall = fluid | buffers;
}

enum class listSegment { fluidNeighbours, wallNeighbours, allNeighbours };

struct loopOptions
{
    ownerKinds owners = sph::owners::fluid;
    listSegment segment = listSegment::allNeighbours;
    bool stored = true;
    int chunk = 0;                  // 0: static schedule; > 0: dynamic with this chunk
};

//- One neighbour b of a, as the pair body sees it
struct neighbour
{
    std::uint32_t b;
    scalar dx, dy, dz, r2, value;
};

using fluidSegment = std::true_type;
using wallSegment = std::false_type;

//- Positions from the particles' predicted-position arrays
struct arrayPositions
{
    const scalar* __restrict x;
    const scalar* __restrict y;
    const scalar* __restrict z;
    explicit arrayPositions(const particleFields& P) : x(P.xp.data()), y(P.yp.data()), z(P.zp.data()) {}
    scalar X(std::size_t i) const { return x[i]; }
    scalar Y(std::size_t i) const { return y[i]; }
    scalar Z(std::size_t i) const { return z[i]; }
};

//- Positions from a packed neighbour state (a struct per particle with x, y, z)
template<class T>
struct packedPositions
{
    const T* __restrict s;
    explicit packedPositions(const T* p) : s(p) {}
    scalar X(std::size_t i) const { return s[i].x; }
    scalar Y(std::size_t i) const { return s[i].y; }
    scalar Z(std::size_t i) const { return s[i].z; }
};

//- Every owner kept: the default owner selection beyond the kind mask
struct allOwners
{
    constexpr bool operator()(std::size_t) const { return true; }
};

template<int D, class Pos, class Select, class Init, class Pair, class Finish>
void forEachPair(const cellList& cells, const particleFields& P, const loopOptions& loop, const Pos& pos,
                 Select&& select, Init&& init, Pair&& pair, Finish&& finish)
{
    const std::size_t n = P.nOwned;
    const std::int32_t* kind = P.kind.data();
    const ownerKinds kinds = loop.owners;
    const listSegment seg = loop.segment;
    const bool stored = loop.stored;
    auto run = [&](std::size_t j0, std::size_t j1, std::size_t a, auto& acc, const std::uint32_t* nbr,
                   const scalar* val, scalar xa, scalar ya, scalar za, auto tag)
    {
        for (std::size_t j = j0; j < j1; ++j)
        {
            const std::uint32_t b = nbr[j];
            const scalar dx = xa - pos.X(b), dy = ya - pos.Y(b);
            const scalar dz = D == 3 ? za - pos.Z(b) : scalar(0);
            const scalar r2 = dx*dx + dy*dy + dz*dz;
            pair(acc, a, neighbour{b, dx, dy, dz, r2, stored ? val[j] : scalar(0)}, tag);
        }
    };
    auto visit = [&](std::size_t a)
    {
        if (!kinds.has(kind[a]) || !select(a)) return;
        auto acc = init(a);
        const scalar xa = pos.X(a), ya = pos.Y(a), za = pos.Z(a);
        const std::uint32_t* nbr = cells.begin(a);
        const scalar* val = cells.values(a);
        const std::size_t m = std::size_t(cells.end(a) - nbr), mF = cells.nFluidNeighbours(a);
        if (seg != listSegment::wallNeighbours) run(0, mF, a, acc, nbr, val, xa, ya, za, fluidSegment{});
        if (seg != listSegment::fluidNeighbours) run(mF, m, a, acc, nbr, val, xa, ya, za, wallSegment{});
        finish(a, acc);
    };
    if (loop.chunk > 0)
    {
        #pragma omp parallel for schedule(dynamic, loop.chunk)
        for (std::size_t a = 0; a < n; ++a) visit(a);
    }
    else
    {
        #pragma omp parallel for schedule(static)
        for (std::size_t a = 0; a < n; ++a) visit(a);
    }
}

//- The common case: the particles' own positions, every owner of the mask
template<int D, class Init, class Pair, class Finish>
void forEachPair(const cellList& cells, const particleFields& P, const loopOptions& loop,
                 Init&& init, Pair&& pair, Finish&& finish)
{
    forEachPair<D>(cells, P, loop, arrayPositions(P), allOwners{}, init, pair, finish);
}

//- The short form for one owner kind, all neighbours, dynamic schedule:
//  pair(acc, a, b, dx, dy, dz, r2, value) with the stored value
template<int D, class Init, class Pair, class Finish>
void pairLoopStored(const cellList& cells, const particleFields& P, particleKind kind,
                    Init&& init, Pair&& pair, Finish&& finish)
{
    forEachPair<D>(cells, P, loopOptions{ownerKinds::of(kind), listSegment::allNeighbours, true, 256}, init,
        [&](auto& acc, std::size_t a, const neighbour& nb, auto)
        { pair(acc, a, nb.b, nb.dx, nb.dy, nb.dz, nb.r2, nb.value); },
        finish);
}

//- As pairLoopStored without the stored value: pair(acc, a, b, dx, dy, dz, r2)
template<int D, class Init, class Pair, class Finish>
void pairLoop(const cellList& cells, const particleFields& P, particleKind kind,
              Init&& init, Pair&& pair, Finish&& finish)
{
    forEachPair<D>(cells, P, loopOptions{ownerKinds::of(kind), listSegment::allNeighbours, false, 256}, init,
        [&](auto& acc, std::size_t a, const neighbour& nb, auto)
        { pair(acc, a, nb.b, nb.dx, nb.dy, nb.dz, nb.r2); },
        finish);
}

} // namespace sph
