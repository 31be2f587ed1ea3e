/*---------------------------------------------------------------------------*\
  sph4foam: sums of doubles that do not depend on the order of the terms or on
  how they are split over ranks.

Description
    Function objects sum particle contributions into cells, probes and droplets;
    their output must be the same on 1, 2 or 3 ranks, bit for bit. A double sum
    depends on its order, so each term is first rounded to a whole multiple of a
    quantum q = 2^e (fixed point) and the integers are summed: integer addition
    is associative, so any order and any split gives the same total.

    The quantum comes from a bound on |term| that every rank agrees on (an
    exact reduceMax): the largest term is then about 2^52 quanta, so each term
    keeps a double's precision relative to the largest one. A term is split
    into a high and a low 32-bit part, each summed in int64 (exact for up to
    2^31 terms per slot), so the MPI reduction is an ordinary MPI_SUM of long
    long and the total is hi 2^32 + lo, evaluated in __int128.

Usage
    exactSums s(nSlots, bound);   // bound >= max |term| on every rank (same on all)
    s.add(slot, term);            // any order, any thread split (one thread per slot)
    s.reduce();                   // sum over the ranks (Pstream::reduceSum)
    double v = s.value(slot);
\*---------------------------------------------------------------------------*/
#pragma once

#include "Pstream.H"

#include <cmath>
#include <cstdint>
#include <vector>

namespace sph
{

class exactSums
{
public:
    //- nSlots sums whose terms are bounded by |term| <= bound (the same on every rank)
    exactSums(std::size_t nSlots, double bound)
        : hi_(nSlots, 0), lo_(nSlots, 0)
    {
        int e = 0;
        std::frexp(bound > 0 && std::isfinite(bound) ? bound : 1.0, &e);
        exponent_ = e - 52;                 // |term| < 2^e = 2^52 quanta
        scale_ = std::ldexp(1.0, -exponent_);
    }

    std::size_t size() const { return hi_.size(); }

    void add(std::size_t slot, double term)
    {
        const long long n = std::llround(term*scale_);       // |n| <= 2^52
        // floor division by 2^32 (arithmetic shift), so lo is in [0, 2^32)
        const long long h = n >> 32;
        hi_[slot] += h;
        lo_[slot] += n - (h << 32);
    }

    //- Add another (thread-local) set of sums with the same quantum
    void add(const exactSums& o)
    {
        for (std::size_t i = 0; i < hi_.size(); ++i) { hi_[i] += o.hi_[i]; lo_[i] += o.lo_[i]; }
    }

    //- Sum over the ranks (exact)
    void reduce()
    {
        Pstream::reduceSum(hi_);
        Pstream::reduceSum(lo_);
    }

    double value(std::size_t slot) const
    {
        const __int128 n = (__int128)hi_[slot]*((__int128)1 << 32) + lo_[slot];
        return std::ldexp(double(n), exponent_);
    }

    //- A copy with the same quantum and zero sums (for per-thread accumulation)
    exactSums emptyCopy() const
    {
        exactSums z(*this);
        std::fill(z.hi_.begin(), z.hi_.end(), 0);
        std::fill(z.lo_.begin(), z.lo_.end(), 0);
        return z;
    }

private:
    std::vector<long long> hi_, lo_;
    int exponent_ = 0;
    double scale_ = 1;
};

} // namespace sph
