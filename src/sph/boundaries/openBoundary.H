/*---------------------------------------------------------------------------*\
  sph4foam: open boundaries (inlets and outlets) by buffer zones
  (Braun et al. 2015a; extrapolation after Tafuni et al. 2018; the outlet's
  characteristic condition after Lastiwka, Basa and Quinlan 2009).

Description
    Each patch has a marker plane (patchFootprint: centre, normal along the
    flow, footprint) and a buffer of 'layers' lattice layers, layers*dx deep:
    upstream of the marker for an inlet (s in [-L, 0)), downstream for an outlet
    (s in [0, L)). Buffer particles complete the kernel support of the fluid
    near the marker: they count as particles of their phase in every sum
    (density, colour gradient, pressure, viscosity, continuity), but get no
    force of their own.

    Inlet (one phase): buffer particles move with the mean of the prescribed
    profile, ramp(t) U(xi) n, and carry its velocity (with the fluctuations)
    in the pair sums. Their pressure is extrapolated from the fluid at the
    mirror point x_m = x_b - 2 s n (first order, below), or prescribed; the
    density follows from the phase's equation of state. A buffer particle that
    crosses the marker (s >= 0) becomes fluid, and a new buffer particle with
    a new unique id takes its place one buffer depth upstream on the same
    lattice row, so every row keeps the lattice spacing.

    Outlet (any phase): a fluid particle that enters the buffer within the
    footprint becomes an outlet buffer particle; it moves with the velocity
    extrapolated from its mirror point and is deleted when it leaves the
    buffer (s >= L); one that goes back (s < 0) becomes fluid again. Pressure:
        none            p_b = p_out(t)
        characteristic  (default) the outgoing characteristic J2 = rho c u_n' + p'
                        of the linearised Euler equations about (p_out, U_ref) is
                        taken from the mirror point, the incoming one is zero:
                        p_b = p_out + J2/2, u_n,b = U_ref + J2/(2 rho c).
                        U_ref is the buffer's mean u_n per tile of dx over the
                        footprint (a sheared profile is its own reference), relaxed
                        with the time constant relaxTime (default 100 L/c), so that a
                        pressure pulse leaves through the outlet while the mean
                        level follows the flow.
    with rho c of each particle's own phase.

    First-order extrapolation at the mirror point x_m, over the fluid particles
    a within the support: the kernel-corrected system
        [ sum V W        sum V W (x_a - x_m)^T   ] [ f(x_m)    ]   [ sum V f W    ]
        [ sum V gradW    sum V gradW (x_a-x_m)^T ] [ grad f    ] = [ sum V f gradW]
    (gradW = grad_x W(x_m - x_a)); f_b = f(x_m) + (x_b - x_m).grad f. Where the
    system is singular (few neighbours, near a corner) the Shepard value
    sum V f W / sum V W is used (zeroth order). 'extrapolation zerothOrder |
    firstOrder' chooses per patch. Defaults: the outlet extrapolates its
    velocity (and the characteristic's J2) to first order; the inlet its
    pressure to zeroth order: the first-order extrapolation over up to two
    buffer depths amplified the pressure noise of a 3D coaxial inflow at Re 300
    into backflow through the marker and a blow-up (zeroth order: no blow-up).

Usage (system/sphSetParticlesDict)
    openBoundaries
    {
        in
        {
            type        inlet;
            phase       water;
            geometry    { type rectangle; centre (0 0 0); normal (1 0 0); halfExtents (0.5 0 0); }
            layers      auto;               // auto: the kernel support (x (2 + normalSmoothing) with surface tension)
            pressure    extrapolated;       // extrapolated | a value or Function1 of time (prescribed)
            extrapolation zerothOrder;      // zerothOrder (inlet default) | firstOrder
            profile     { type uniform; mean 1; }       // see inletProfile.H
            ramp        1;                  // Function1 of time multiplying the velocity
        }
        out
        {
            type        outlet;
            geometry    { type rectangle; centre (10 0 0); normal (1 0 0); halfExtents (0.5 0 0); }
            layers      auto;
            pressure    0;                  // p_out, a Function1 of time
            nonReflecting characteristic;   // characteristic | none
            relaxTime   auto;               // U_ref's time constant (auto: 100 L/c)
        }
    }
\*---------------------------------------------------------------------------*/
#pragma once

#include "dictionary.H"
#include "function1.H"
#include "inletProfile.H"
#include "patchFootprint.H"
#include "primitives.H"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <vector>

namespace sph
{

struct sphModel;

struct openBoundaryPatch
{
    enum class kindType { inlet, outlet };
    enum class outletTreatment { none, characteristic };

    word name;
    kindType kind = kindType::inlet;
    int phase = -1;                 // inlet: its phase; outlet: -1 (any)
    patchFootprint fp;
    int layers = 0;
    scalar depth = 0;               // layers dx

    // inlet
    std::shared_ptr<inletProfile> profile;
    function1 ramp;
    bool pressurePrescribed = false;    // inlet: pressure is a function of time

    // both: prescribed pressure (outlet: p_out)
    function1 pressure;
    //- extrapolation from the mirror point: first order (corrected gradient) or
    //  zeroth order (Shepard); defaults: inlet zeroth, outlet first (see above)
    bool firstOrder = false;

    // outlet
    outletTreatment treatment = outletTreatment::characteristic;
    scalar relaxTime = 0;
    //- the reference velocity U_ref of the characteristic condition is kept per
    //  tile of dx (x dx) over the footprint's bounding box, so that a sheared
    //  outflow profile (Poiseuille) is its own reference and only the acoustic
    //  part is treated: tiles bins1 x bins2, their offset in the solver's list
    int bins1 = 1, bins2 = 1;
    std::size_t binOffset = 0;
    scalar binExtent1 = 0, binExtent2 = 0, binSize = 1;
    int nBins() const { return bins1*bins2; }
    int binOf(const Vec3& x) const
    {
        const int i = std::clamp(int(std::floor((fp.eta(x) + binExtent1)/binSize)), 0, bins1 - 1);
        const int j = bins2 > 1 ? std::clamp(int(std::floor((fp.zeta(x) + binExtent2)/binSize)), 0, bins2 - 1) : 0;
        return i + bins1*j;
    }

    bool isInlet() const { return kind == kindType::inlet; }
};

//- Read the setup dictionary's openBoundaries (after the phases, h and R of the
//  model are known)
std::vector<openBoundaryPatch> readOpenBoundaries(const dictionary& setup, const sphModel& model,
                                                  const std::filesystem::path& caseDir);

//- Layout of the open boundaries' restart state (particle file attribute
//  boundaryState), nB open boundaries, nP phases, nR reference-velocity tiles:
//      in[nB][nP], toOutlet[nB][nP], out[nB][nP], lost[nP], uRef[nR]
//  (cumulative masses since time 0: the counters are part of the state so that a
//  restarted run and -postProcess continue them)
struct openBoundaryState
{
    std::size_t nB = 0, nP = 0, nR = 0;
    std::size_t size() const { return 3*nB*nP + nP + nR; }
    std::size_t in(std::size_t b, std::size_t p) const { return b*nP + p; }
    std::size_t toOutlet(std::size_t b, std::size_t p) const { return nB*nP + b*nP + p; }
    std::size_t out(std::size_t b, std::size_t p) const { return 2*nB*nP + b*nP + p; }
    std::size_t lost(std::size_t p) const { return 3*nB*nP + p; }
    std::size_t uRef(std::size_t k) const { return 3*nB*nP + nP + k; }

    static openBoundaryState of(const std::vector<openBoundaryPatch>& obs, std::size_t nPhases)
    {
        openBoundaryState L{obs.size(), nPhases, 0};
        for (const auto& ob : obs) if (!ob.isInlet()) L.nR += std::size_t(ob.nBins());
        return L;
    }
};

namespace openBoundary
{

//- Accumulates the first-order corrected extrapolation system at a mirror point
//  for nf fields at once (nf <= 4)
template<int D>
struct mirrorSums
{
    scalar A[D + 1][D + 1] = {};
    scalar b[4][D + 1] = {};
    scalar sumVW = 0;
    int n = 0;

    //- r = x_a - x_m, W and gradW = grad_x W(x_m - x_a) = -F r (F of the kernel: grad W(r_ab) = F r_ab)
    void add(scalar V, scalar W, scalar F, const scalar (&r)[3], const scalar* f, int nf)
    {
        scalar row0[D + 1], g[D];
        row0[0] = V*W;
        for (int i = 0; i < D; ++i) { row0[i + 1] = V*W*r[i]; g[i] = -F*r[i]*V; }
        for (int k = 0; k <= D; ++k) A[0][k] += row0[k];
        for (int i = 0; i < D; ++i)
        {
            A[i + 1][0] += g[i];
            for (int k = 0; k < D; ++k) A[i + 1][k + 1] += g[i]*r[k];
        }
        for (int q = 0; q < nf; ++q)
        {
            b[q][0] += V*W*f[q];
            for (int i = 0; i < D; ++i) b[q][i + 1] += g[i]*f[q];
        }
        sumVW += V*W;
        ++n;
    }

    //- f_b = f(x_m) + d.grad f, d = x_b - x_m (first order); Shepard where the
    //  system is singular. Returns false when there is no neighbour at all.
    bool extrapolate(const scalar (&d)[3], scalar* out, int nf, bool firstOrder = true) const
    {
        if (n == 0 || !(sumVW > 0)) return false;
        if (firstOrder && n > D + 1)
        {
            // Gaussian elimination with partial pivoting on a copy
            constexpr int N = D + 1;
            scalar M[N][N + 4];
            for (int i = 0; i < N; ++i)
            {
                for (int k = 0; k < N; ++k) M[i][k] = A[i][k];
                for (int q = 0; q < nf; ++q) M[i][N + q] = b[q][i];
            }
            // scale for the singularity test: the zeroth-order row's diagonal and the gradient block's
            scalar scale = 0;
            for (int i = 1; i < N; ++i) scale = std::max(scale, std::abs(A[i][i]));
            bool ok = scale > 0;
            for (int c = 0; c < N && ok; ++c)
            {
                int piv = c;
                for (int i = c + 1; i < N; ++i) if (std::abs(M[i][c]) > std::abs(M[piv][c])) piv = i;
                const scalar ref = c == 0 ? std::abs(A[0][0]) : scale;
                if (!(std::abs(M[piv][c]) > 1e-3*ref)) { ok = false; break; }
                if (piv != c) for (int k = 0; k < N + nf; ++k) std::swap(M[c][k], M[piv][k]);
                for (int i = c + 1; i < N; ++i)
                {
                    const scalar fct = M[i][c]/M[c][c];
                    for (int k = c; k < N + nf; ++k) M[i][k] -= fct*M[c][k];
                }
            }
            if (ok)
            {
                for (int q = 0; q < nf; ++q)
                {
                    scalar x[N];
                    for (int i = N - 1; i >= 0; --i)
                    {
                        scalar s = M[i][N + q];
                        for (int k = i + 1; k < N; ++k) s -= M[i][k]*x[k];
                        x[i] = s/M[i][i];
                    }
                    scalar v = x[0];
                    for (int i = 0; i < D; ++i) v += d[i]*x[i + 1];
                    out[q] = v;
                }
                return true;
            }
        }
        for (int q = 0; q < nf; ++q) out[q] = b[q][0]/sumVW;
        return true;
    }
};

//- Characteristic outlet (Lastiwka et al. 2009): with J2 = rho c (u_n - U_ref) + (p - p_out)
//  taken from the fluid and no incoming wave, the buffer's pressure and normal velocity
inline void characteristicOutlet(scalar pMirror, scalar unMirror, scalar pOut, scalar Uref, scalar rho, scalar c,
                                 scalar& pB, scalar& unB)
{
    const scalar J2 = rho*c*(unMirror - Uref) + (pMirror - pOut);
    pB = pOut + 0.5*J2;
    unB = Uref + 0.5*J2/(rho*c);
}

} // namespace openBoundary
} // namespace sph
