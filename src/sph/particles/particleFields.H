/*---------------------------------------------------------------------------*\
  sph4foam: struct-of-arrays particle storage.

Description
    One contiguous array per field, all of the same length. The first nOwned
    entries are this process's particles, sorted by neighbour-search cell so that
    a cell's particles are contiguous; entries from nOwned on are ghosts (periodic
    images, then the halo particles of other ranks), rebuilt every step. The
    order is not state: every sum runs in the canonical (cell, id) order of the
    cell list's index, so a shuffled file gives the same results bit for bit.

    State (what a write holds and a restart reads, so that a restarted run
    continues bit for bit): id, kind, phase, patch, mass, position, velocity,
    density, the acceleration and density rate of the last evaluation.
    Work fields (predicted position/velocity, pressure, volume) are derived.

    Every field is registered in fields(), so sorting, resizing, ghost copies
    and I/O never miss one.
\*---------------------------------------------------------------------------*/
#pragma once

#include "primitives.H"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace sph
{

enum class particleKind : std::int32_t { fluid = 0, wall = 1, inletBuffer = 2, outletBuffer = 3 };

class particleFields
{
public:
    // identity
    std::vector<label> id;
    std::vector<std::int32_t> kind, phase, patch;
    // state
    std::vector<scalar> m;              // mass (constant)
    std::vector<scalar> x, y, z;        // position at the start of the step
    std::vector<scalar> ux, uy, uz;     // velocity at the start of the step
    std::vector<scalar> rho;            // density (state in the continuity mode)
    std::vector<scalar> ax, ay, az;     // acceleration of the last evaluation
    std::vector<scalar> drho;           // density rate of the last evaluation
    // work
    std::vector<scalar> xp, yp, zp;     // predicted position (walls: = position)
    std::vector<scalar> uxp, uyp, uzp;  // predicted velocity (walls: extrapolated wall velocity)
    std::vector<scalar> rhop;           // density at the predicted state
    std::vector<scalar> p;              // pressure
    std::vector<scalar> V;              // volume

    std::size_t nOwned = 0;

    std::size_t size() const { return id.size(); }

    //- A registered field: name, pointer, whether it is restart state
    struct scalarField { const char* name; std::vector<scalar>* data; bool state; };
    struct intField { const char* name; std::vector<std::int32_t>* data; };

    std::vector<scalarField> scalarFields();
    std::vector<intField> intFields();

    void resize(std::size_t n);
    void reserve(std::size_t n);

    //- Reorder the first n entries: new[i] = old[order[i]] (n = order.size() <= size())
    void permute(const std::vector<std::uint32_t>& order);

    //- Append a copy of particle i (for ghosts); returns the new index
    std::size_t appendCopy(std::size_t i);
    //- Append copies of the particles src (for ghosts), in that order
    void appendCopies(const std::vector<std::uint32_t>& src);

    //- Append all of other's particles (every registered field)
    void append(particleFields& other);

    //- Drop ghosts
    void truncateToOwned() { resize(nOwned); }

    //- Bytes held per particle by the registered fields
    std::size_t bytesPerParticle();

    //- Parallel transfer: append the particles idx, every registered field, to buf
    //  as one record each, their positions (x and xp) shifted by shift[k] (a
    //  periodic image; shift empty: none); unpackAppend appends the records of
    //  buf (from any rank) as new particles
    void pack(const std::vector<std::uint32_t>& idx, const std::vector<Vec3>& shift, std::vector<char>& buf);
    //  (a record is bytesPerParticle() long)
    std::size_t unpackAppend(const std::vector<char>& buf);
};

} // namespace sph
