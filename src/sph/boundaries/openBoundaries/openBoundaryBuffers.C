// sph4foam: the buffers' kinematics, restart state and reference velocity
// (openBoundaryBuffers.H).
#include "openBoundaryBuffers.H"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sph
{

namespace
{
constexpr std::int32_t inletKind = std::int32_t(particleKind::inletBuffer);
constexpr std::int32_t outletKind = std::int32_t(particleKind::outletBuffer);
}

openBoundaryBuffers::openBoundaryBuffers(const sphModel& model, const particleFields& P)
    : model_(model)
{
    const std::size_t nOb = model.openBoundaries.size(), nPh = model.phases.size();
    counters_.in.assign(nOb, std::vector<scalar>(nPh, 0));
    counters_.toOutlet = counters_.out = counters_.in;
    counters_.lost.assign(nPh, 0);
    setBoundaryState({});

    // Each inlet delivers exactly rho0 ramp Ubar A: its buffer's lattice columns
    // sample the footprint (a disc of radius 3 dx has 32 columns, 3.2 dx^2 more
    // than pi R^2), so the profile is scaled by Ubar A / sum_columns U dx^(d-1)
    // (a sum over the buffer particles, `layers` per column: the same at any time)
    inletScale_.assign(nOb, 1);
    const int nW = int(model.walls.size());
    std::vector<scalar> flux(nOb, 0);
    const scalar cell = std::pow(model.dx, model.dim);
    std::vector<keyedTerm> terms;
    for (std::size_t i = 0; i < P.size(); ++i)
        if (P.kind[i] == inletKind)
        {
            const auto& ob = model.openBoundaries[P.patch[i] - nW];
            terms.push_back({P.id[i], P.patch[i] - nW, 0,
                             ob.profile->meanNormal(Vec3(P.x[i], P.y[i], P.z[i]))*cell/ob.depth});
        }
    orderedSum(terms, flux);
    for (std::size_t o = 0; o < nOb; ++o)
    {
        const auto& ob = model.openBoundaries[o];
        if (ob.isInlet() && flux[o] > 0) inletScale_[o] = ob.profile->mean()*ob.fp.area()/flux[o];
    }
}

scalar openBoundaryBuffers::inletFactor(const openBoundaryPatch& ob, scalar t) const
{
    return ob.ramp.value(t)*inletScale_[std::size_t(&ob - model_.openBoundaries.data())];
}

std::vector<double> openBoundaryBuffers::boundaryState() const
{
    const openBoundaryState L = openBoundaryState::of(model_.openBoundaries, model_.phases.size());
    if (L.nB == 0) return {};
    std::vector<double> s(L.size(), 0);
    for (std::size_t b = 0; b < L.nB; ++b)
        for (std::size_t p = 0; p < L.nP; ++p)
        {
            s[L.in(b, p)] = counters_.in[b][p];
            s[L.toOutlet(b, p)] = counters_.toOutlet[b][p];
            s[L.out(b, p)] = counters_.out[b][p];
        }
    for (std::size_t p = 0; p < L.nP; ++p) s[L.lost(p)] = counters_.lost[p];
    for (std::size_t k = 0; k < L.nR; ++k) s[L.uRef(k)] = uRef_[k];
    return s;
}

void openBoundaryBuffers::setBoundaryState(const std::vector<double>& state)
{
    const openBoundaryState L = openBoundaryState::of(model_.openBoundaries, model_.phases.size());
    uRef_.assign(L.nR, std::numeric_limits<double>::quiet_NaN());   // NaN: not yet seen
    if (L.nB == 0 || state.size() != L.size()) return;
    for (std::size_t b = 0; b < L.nB; ++b)
        for (std::size_t p = 0; p < L.nP; ++p)
        {
            counters_.in[b][p] = state[L.in(b, p)];
            counters_.toOutlet[b][p] = state[L.toOutlet(b, p)];
            counters_.out[b][p] = state[L.out(b, p)];
        }
    for (std::size_t p = 0; p < L.nP; ++p) counters_.lost[p] = state[L.lost(p)];
    for (std::size_t k = 0; k < L.nR; ++k) uRef_[k] = state[L.uRef(k)];
}

void openBoundaryBuffers::predict(particleFields& P, scalar dt, scalar time) const
{
    // inlet buffers move with the mean profile (not the fluctuations: the lattice
    // stays intact), outlet buffers with their extrapolated velocity
    const auto& obs = model_.openBoundaries;
    const int nW = int(model_.walls.size());
    const scalar hdt = 0.5*dt;
    #pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < P.nOwned; ++i)
    {
        const std::int32_t k = P.kind[i];
        if (k == inletKind)
        {
            const auto& ob = obs[P.patch[i] - nW];
            const Vec3 r(P.x[i], P.y[i], P.z[i]);
            const Vec3 d = (hdt*inletFactor(ob, time)*ob.profile->meanNormal(r))*ob.fp.normal;
            P.xp[i] = r.x + d.x; P.yp[i] = r.y + d.y; P.zp[i] = r.z + d.z;
            P.rhop[i] = P.rho[i];
        }
        else if (k == outletKind)
        {
            P.xp[i] = P.x[i] + hdt*P.ux[i];
            P.yp[i] = P.y[i] + hdt*P.uy[i];
            P.zp[i] = P.z[i] + hdt*P.uz[i];
            P.rhop[i] = P.rho[i];
        }
    }
}

void openBoundaryBuffers::correct(particleFields& P, scalar dt, scalar time) const
{
    const auto& obs = model_.openBoundaries;
    const int nW = int(model_.walls.size());
    const scalar tMid = time + 0.5*dt, tEnd = time + dt;
    #pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < P.nOwned; ++i)
    {
        const std::int32_t k = P.kind[i];
        if (k != inletKind && k != outletKind) continue;
        if (k == inletKind)
        {
            const auto& ob = obs[P.patch[i] - nW];
            Vec3 r(P.x[i], P.y[i], P.z[i]);
            r += (dt*inletFactor(ob, tMid)*ob.profile->meanNormal(r))*ob.fp.normal;
            P.x[i] = r.x; P.y[i] = r.y; P.z[i] = r.z;
            const Vec3 u = ob.profile->velocity(r, tEnd, inletFactor(ob, tEnd));
            P.ux[i] = u.x; P.uy[i] = u.y; P.uz[i] = u.z;
        }
        else
        {
            P.x[i] += dt*P.uxp[i]; P.y[i] += dt*P.uyp[i]; P.z[i] += dt*P.uzp[i];
            P.ux[i] = P.uxp[i]; P.uy[i] = P.uyp[i]; P.uz[i] = P.uzp[i];
        }
        if (model_.dim == 2) { P.z[i] = 0; P.uz[i] = 0; }
        P.rho[i] = P.rhop[i];
        P.ax[i] = P.ay[i] = P.az[i] = 0;
        P.drho[i] = 0;
    }
}

void openBoundaryBuffers::relaxReference(const particleFields& P, scalar dt)
{
    // a serial sum in index order, then in id order over all ranks: the same
    // bits on any thread or rank count
    const auto& obs = model_.openBoundaries;
    const int nW = int(model_.walls.size());
    std::vector<scalar> sum(uRef_.size(), 0), cnt(uRef_.size(), 0);
    std::vector<keyedTerm> terms;
    for (std::size_t i = 0; i < P.nOwned; ++i)
        if (P.kind[i] == outletKind)
        {
            const auto& ob = obs[P.patch[i] - nW];
            const std::size_t k = ob.binOffset + std::size_t(ob.binOf(Vec3(P.xp[i], P.yp[i], P.zp[i])));
            terms.push_back({P.id[i], std::int32_t(k), 0, mirrorUn_[i]});
        }
    orderedSum(terms, sum);
    for (const keyedTerm& t : terms) cnt[std::size_t(t.bin)] += 1;
    for (const auto& ob : obs)
    {
        if (ob.isInlet()) continue;
        const scalar w = std::min(scalar(1), dt/ob.relaxTime);
        for (std::size_t k = ob.binOffset; k < ob.binOffset + std::size_t(ob.nBins()); ++k)
        {
            if (cnt[k] == 0) continue;
            const scalar mean = sum[k]/cnt[k];
            uRef_[k] = std::isnan(uRef_[k]) ? mean : uRef_[k] + w*(mean - uRef_[k]);
        }
    }
}

} // namespace sph
