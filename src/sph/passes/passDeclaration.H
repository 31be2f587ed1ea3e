/*---------------------------------------------------------------------------*\
  sph4foam: what a pass reads of its neighbours and what it produces, and the
  halo refresh that follows from it.

Description
    Every pass of an evaluation declares, as a constexpr passDeclaration, the
    fields it reads of its neighbours (ghosts included) and the fields it
    writes for the owned particles. haloTracker keeps the set of fields whose
    ghost copies are stale: new ghosts (makeGhosts: remote ghosts carry only
    id, kind, phase, patch and position) make the particle state stale, a pass
    makes what it produces stale, and before a pass runs the stale fields it
    reads are copied to the ghosts, in one updateGhosts call (one message per
    neighbour rank). A ghost then holds its source's value at the time it is
    read, as the hand-written refresh lists did, so the results are the same.
\*---------------------------------------------------------------------------*/
#pragma once

#include "cellList.H"

#include <array>
#include <cstdint>
#include <vector>

namespace sph
{

//- The fields a halo refresh can copy (bit masks)
namespace haloField
{
enum : std::uint32_t
{
    rhop = 1u << 0, V = 1u << 1, p = 1u << 2, uxp = 1u << 3, uyp = 1u << 4, uzp = 1u << 5,
    nx = 1u << 6, ny = 1u << 7, nz = 1u << 8, dist = 1u << 9,
    smoothX = 1u << 10, smoothY = 1u << 11, smoothZ = 1u << 12,
    count = 13
};
inline constexpr std::uint32_t velocity = uxp | uyp | uzp;
inline constexpr std::uint32_t normal = nx | ny | nz;
inline constexpr std::uint32_t smoothed = smoothX | smoothY | smoothZ;
//- What a new ghost lacks until refreshed: the predicted state
inline constexpr std::uint32_t state = rhop | V | p | velocity;
}

struct passDeclaration
{
    const char* name;
    std::uint32_t neighbourReads;   // fields read of a's neighbours
    std::uint32_t produces;         // fields written for owned particles
};

class haloTracker
{
public:
    explicit haloTracker(cellList& cells) : cells_(cells) {}

    //- The vector holding field f (owned particles, then ghosts)
    void bind(std::uint32_t f, std::vector<scalar>& v) { table_[index(f)] = &v; }

    //- makeGhosts has run: every ghost's state is to be copied
    void ghostsMade() { stale_ = haloField::state; }

    //- Copy the stale fields the pass reads to the ghosts
    void before(const passDeclaration& pass) { refresh(stale_ & pass.neighbourReads); }
    void after(const passDeclaration& pass) { stale_ |= pass.produces; }

    void refresh(std::uint32_t fields);

private:
    cellList& cells_;
    std::array<std::vector<scalar>*, haloField::count> table_{};
    std::uint32_t stale_ = haloField::state;
    static int index(std::uint32_t f) { int i = 0; while (!(f & 1u)) { f >>= 1; ++i; } return i; }
};

} // namespace sph
