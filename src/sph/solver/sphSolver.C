#include "sphSolver.H"
#include "pairLoop.H"
#include "pairTerms.H"
#include "Pstream.H"
#include "predictorCorrector.H"
#include "wallExtrapolation.H"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <limits>
#include <omp.h>

namespace sph
{

namespace
{
//- Inverse of a symmetric D x D matrix (D = 2, 3); false when (near) singular
template<int D>
bool invertSymmetric(const scalar (&M)[3][3], scalar (&Mi)[3][3])
{
    if (D == 2)
    {
        const scalar det = M[0][0]*M[1][1] - M[0][1]*M[1][0];
        const scalar scale = M[0][0]*M[0][0] + M[1][1]*M[1][1];
        if (!(std::abs(det) > 1e-6*scale)) return false;
        Mi[0][0] = M[1][1]/det; Mi[1][1] = M[0][0]/det;
        Mi[0][1] = -M[0][1]/det; Mi[1][0] = -M[1][0]/det;
        return true;
    }
    const scalar c00 = M[1][1]*M[2][2] - M[1][2]*M[2][1];
    const scalar c01 = M[1][2]*M[2][0] - M[1][0]*M[2][2];
    const scalar c02 = M[1][0]*M[2][1] - M[1][1]*M[2][0];
    const scalar det = M[0][0]*c00 + M[0][1]*c01 + M[0][2]*c02;
    const scalar tr = std::abs(M[0][0]) + std::abs(M[1][1]) + std::abs(M[2][2]);
    if (!(std::abs(det) > 1e-9*tr*tr*tr)) return false;
    Mi[0][0] = c00/det; Mi[1][0] = c01/det; Mi[2][0] = c02/det;
    Mi[0][1] = (M[0][2]*M[2][1] - M[0][1]*M[2][2])/det;
    Mi[1][1] = (M[0][0]*M[2][2] - M[0][2]*M[2][0])/det;
    Mi[2][1] = (M[0][1]*M[2][0] - M[0][0]*M[2][1])/det;
    Mi[0][2] = (M[0][1]*M[1][2] - M[0][2]*M[1][1])/det;
    Mi[1][2] = (M[0][2]*M[1][0] - M[0][0]*M[1][2])/det;
    Mi[2][2] = (M[0][0]*M[1][1] - M[0][1]*M[1][0])/det;
    return true;
}

constexpr std::int32_t fluidKind = std::int32_t(particleKind::fluid);
constexpr std::int32_t wallKind = std::int32_t(particleKind::wall);
constexpr std::int32_t inletKind = std::int32_t(particleKind::inletBuffer);
constexpr std::int32_t outletKind = std::int32_t(particleKind::outletBuffer);
inline bool isBuffer(std::int32_t k) { return k == inletKind || k == outletKind; }
}

sphSolver::sphSolver(const sphModel& model, particleFields& P)
    : model_(model), P_(P), cells_(model.domain, model.R, model.dim)
{
    for (const auto& ph : model.phases)
    {
        nuOf_.push_back(ph.nu);
        cOf_.push_back(ph.eos.c);
    }
    P_.nOwned = P_.size();
    const std::size_t nOb = model.openBoundaries.size(), nPh = model.phases.size();
    hasBuffers_ = nOb > 0;
    counters_.in.assign(nOb, std::vector<scalar>(nPh, 0));
    counters_.toOutlet = counters_.out = counters_.in;
    counters_.lost.assign(nPh, 0);
    for (std::size_t i = 0; i < P_.size(); ++i) nextId_ = std::max<label>(nextId_, P_.id[i] + 1);
    nextId_ = label(Pstream::reduceMax(double(nextId_)));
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
    for (std::size_t i = 0; i < P_.size(); ++i)
        if (P_.kind[i] == inletKind)
        {
            const auto& ob = model.openBoundaries[P_.patch[i] - nW];
            terms.push_back({P_.id[i], P_.patch[i] - nW, 0,
                             ob.profile->meanNormal(Vec3(P_.x[i], P_.y[i], P_.z[i]))*cell/ob.depth});
        }
    orderedSum(terms, flux);
    for (std::size_t o = 0; o < nOb; ++o)
    {
        const auto& ob = model.openBoundaries[o];
        if (ob.isInlet() && flux[o] > 0) inletScale_[o] = ob.profile->mean()*ob.fp.area()/flux[o];
    }
}

void sphSolver::measureCost()
{
    // the work of a particle in the pair loops: a constant plus its list, a wall's
    // list (fluid neighbours only, one extrapolation sum) a third as dear; whole
    // numbers, so that the decomposition's sums are exact in any order
    const std::size_t n = P_.nOwned;
    cost_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
    {
        const auto len = std::size_t(cells_.end(i) - cells_.begin(i));
        cost_[i] = scalar(1 + (P_.kind[i] == wallKind ? len/3 : len));
    }
}

void sphSolver::setDecomposition(const std::vector<Vec3>& boxMin, const std::vector<Vec3>& boxMax)
{
    cells_.setDecomposition(boxMin, boxMax, Pstream::myProcNo());
}

std::vector<sphSolver::keyedTerm> sphSolver::gatherInOrder(const std::vector<keyedTerm>& terms)
{
    std::vector<keyedTerm> all = Pstream::allGather(terms);
    std::sort(all.begin(), all.end(), [](const keyedTerm& a, const keyedTerm& b)
    { return a.id != b.id ? a.id < b.id : (a.type != b.type ? a.type < b.type : a.bin < b.bin); });
    return all;
}

void sphSolver::orderedSum(std::vector<keyedTerm>& terms, std::vector<scalar>& sums)
{
    terms = gatherInOrder(terms);
    for (const keyedTerm& t : terms) sums.at(std::size_t(t.bin)) += t.v;
}

scalar sphSolver::inletFactor(const openBoundaryPatch& ob, scalar t) const
{
    return ob.ramp.value(t)*inletScale_[std::size_t(&ob - model_.openBoundaries.data())];
}

std::vector<double> sphSolver::boundaryState() const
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

void sphSolver::setBoundaryState(const std::vector<double>& state)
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

std::size_t sphSolver::bytesPerParticle() const
{
    const std::size_t n = std::max<std::size_t>(P_.nOwned, 1);
    std::size_t work = nearWall_.capacity() + pack_.capacity()*sizeof(packedState)
                     + (gradC_.capacity() + mirrorUn_.capacity())*sizeof(scalar);
    for (const auto* v : {&gcx_, &gcy_, &gcz_, &nx_, &ny_, &nz_, &kappa_, &sigma_, &dist_})
        work += v->capacity()*sizeof(scalar);
    for (const auto& v : smooth_) work += v.capacity()*sizeof(scalar);
    return P_.bytesPerParticle() + (cells_.bytes() + work)/n;
}

// ---------------------------------------------------------------- time step

scalar sphSolver::stableDeltaT(std::string& limiter) const
{
    const std::size_t n = P_.nOwned;
    scalar maxUc = 0, maxA = 0, maxNu = 0;
    long long nBad = 0;     // std::max drops a NaN: non-finite states are counted apart
    #pragma omp parallel for reduction(max : maxUc, maxA) reduction(+ : nBad) schedule(static)
    for (std::size_t i = 0; i < n; ++i)
    {
        if (P_.kind[i] == wallKind) continue;
        const scalar u = std::sqrt(P_.ux[i]*P_.ux[i] + P_.uy[i]*P_.uy[i] + P_.uz[i]*P_.uz[i]);
        const scalar a = std::sqrt(P_.ax[i]*P_.ax[i] + P_.ay[i]*P_.ay[i] + P_.az[i]*P_.az[i]);
        if (!std::isfinite(u + a)) { ++nBad; continue; }
        maxUc = std::max(maxUc, u + cOf_[P_.phase[i]]);
        maxA = std::max(maxA, a);
    }
    if (model_.viscosity) for (scalar nu : nuOf_) maxNu = std::max(maxNu, nu);
    {
        // a non-finite value on any rank must reach every rank (NaN is not ordered in max)
        std::vector<double> m{maxUc, maxA, nBad == 0 && std::isfinite(maxUc) && std::isfinite(maxA) ? 0.0 : 1.0};
        Pstream::reduceMax(m);
        maxUc = m[0]; maxA = m[1];
        if (m[2] > 0) maxUc = std::numeric_limits<scalar>::infinity();
    }

    const scalar h = model_.h;
    const scalar inf = std::numeric_limits<scalar>::infinity();
    const scalar dtC = maxUc > 0 ? model_.dt.C1*h/maxUc : inf;
    // the viscous and capillary limits scale with the particle spacing: the fastest
    // modes of the discrete operators are those of the lattice (2 dx wavelength), so
    // with h > dx (e.g. wendlandC2 at h = 1.414 dx) they use dx, not h
    const scalar hs = model_.dx > 0 ? std::min(h, model_.dx) : h;
    const scalar dtV = maxNu > 0 ? model_.dt.C2*hs*hs/maxNu : inf;
    const scalar dtA = maxA > 0 ? model_.dt.C4*std::sqrt(h/maxA) : inf;
    scalar dtS = inf;
    if (model_.surfaceTension.on && model_.surfaceTension.maxSigma() > 0)
    {
        scalar rhoMin = 1e300;
        for (const auto& ph : model_.phases) rhoMin = std::min(rhoMin, ph.eos.rho0);
        dtS = model_.dt.C3*std::sqrt(rhoMin*hs*hs*hs/(2*kernels::pi*model_.surfaceTension.maxSigma()));
    }
    scalar dt = model_.dt.maxDeltaT;
    limiter = "maxDeltaT";
    if (dtC < dt) { dt = dtC; limiter = "acoustic (C1)"; }
    if (dtV < dt) { dt = dtV; limiter = "viscous (C2)"; }
    if (dtS < dt) { dt = dtS; limiter = "capillary (C3)"; }
    if (dtA < dt) { dt = dtA; limiter = "acceleration (C4)"; }
    if (!std::isfinite(maxUc) || !std::isfinite(maxA))
        fatalError(msg() << "Non-finite velocity or acceleration in the particle state: the run has "
                   "blown up. Reduce the time-step coefficients C1..C4 or maxDeltaT in system/sphSchemes, "
                   "check the speed of sound against the flow speed (c >= 10 |u|max), and restart from "
                   "the last written time.", "sphSolver::stableDeltaT");
    return dt;
}

// ---------------------------------------------------------------- integration

void sphSolver::predict(scalar dt)
{
    predictorCorrector::predict(P_, dt, model_.density == densityMode::continuity);
    if (hasBuffers_) predictBuffers(dt);
}

void sphSolver::correct(scalar dt)
{
    predictorCorrector::correct(P_, dt, model_.density == densityMode::continuity);
    if (hasBuffers_) correctBuffers(dt);
    if (model_.shifting.on) shiftParticles(dt);
}

void sphSolver::shiftParticles(scalar dt)
{
    // dr = -A h |u| dt grad C (Skillen et al. 2013), grad C of the evaluation at the
    // predicted state, limited to maxShift dx
    const scalar A = model_.shifting.coefficient, h = model_.h, maxDr = model_.shifting.maxShift*model_.dx;
    #pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < P_.nOwned; ++i)
    {
        if (P_.kind[i] != fluidKind || 3*i + 2 >= gradC_.size()) continue;
        const scalar u = std::sqrt(P_.ux[i]*P_.ux[i] + P_.uy[i]*P_.uy[i] + P_.uz[i]*P_.uz[i]);
        const scalar D = A*h*u*dt;
        scalar sx = -D*gradC_[3*i], sy = -D*gradC_[3*i + 1], sz = model_.dim == 3 ? -D*gradC_[3*i + 2] : scalar(0);
        const scalar s = std::sqrt(sx*sx + sy*sy + sz*sz);
        if (s > maxDr) { const scalar f = maxDr/s; sx *= f; sy *= f; sz *= f; }
        P_.x[i] += sx; P_.y[i] += sy; P_.z[i] += sz;
    }
}

void sphSolver::predictBuffers(scalar dt)
{
    // inlet buffers move with the mean profile (not the fluctuations: the lattice
    // stays intact), outlet buffers with their extrapolated velocity
    const auto& obs = model_.openBoundaries;
    const int nW = int(model_.walls.size());
    const scalar hdt = 0.5*dt;
    #pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < P_.nOwned; ++i)
    {
        const std::int32_t k = P_.kind[i];
        if (k == inletKind)
        {
            const auto& ob = obs[P_.patch[i] - nW];
            const Vec3 r(P_.x[i], P_.y[i], P_.z[i]);
            const Vec3 d = (hdt*inletFactor(ob, time_)*ob.profile->meanNormal(r))*ob.fp.normal;
            P_.xp[i] = r.x + d.x; P_.yp[i] = r.y + d.y; P_.zp[i] = r.z + d.z;
            P_.rhop[i] = P_.rho[i];
        }
        else if (k == outletKind)
        {
            P_.xp[i] = P_.x[i] + hdt*P_.ux[i];
            P_.yp[i] = P_.y[i] + hdt*P_.uy[i];
            P_.zp[i] = P_.z[i] + hdt*P_.uz[i];
            P_.rhop[i] = P_.rho[i];
        }
    }
}

void sphSolver::correctBuffers(scalar dt)
{
    const auto& obs = model_.openBoundaries;
    const int nW = int(model_.walls.size());
    const scalar tMid = time_ + 0.5*dt, tEnd = time_ + dt;
    #pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < P_.nOwned; ++i)
    {
        const std::int32_t k = P_.kind[i];
        if (!isBuffer(k)) continue;
        if (k == inletKind)
        {
            const auto& ob = obs[P_.patch[i] - nW];
            Vec3 r(P_.x[i], P_.y[i], P_.z[i]);
            r += (dt*inletFactor(ob, tMid)*ob.profile->meanNormal(r))*ob.fp.normal;
            P_.x[i] = r.x; P_.y[i] = r.y; P_.z[i] = r.z;
            const Vec3 u = ob.profile->velocity(r, tEnd, inletFactor(ob, tEnd));
            P_.ux[i] = u.x; P_.uy[i] = u.y; P_.uz[i] = u.z;
        }
        else
        {
            P_.x[i] += dt*P_.uxp[i]; P_.y[i] += dt*P_.uyp[i]; P_.z[i] += dt*P_.uzp[i];
            P_.ux[i] = P_.uxp[i]; P_.uy[i] = P_.uyp[i]; P_.uz[i] = P_.uzp[i];
        }
        if (model_.dim == 2) { P_.z[i] = 0; P_.uz[i] = 0; }
        P_.rho[i] = P_.rhop[i];
        P_.ax[i] = P_.ay[i] = P_.az[i] = 0;
        P_.drho[i] = 0;
    }
}

void sphSolver::initialise()
{
    // evaluate at the current state: predicted = current
    const std::size_t n = P_.nOwned;
    for (std::size_t i = 0; i < n; ++i)
    {
        P_.xp[i] = P_.x[i]; P_.yp[i] = P_.y[i]; P_.zp[i] = P_.z[i];
        P_.uxp[i] = P_.ux[i]; P_.uyp[i] = P_.uy[i]; P_.uzp[i] = P_.uz[i];
        P_.rhop[i] = P_.rho[i];
    }
    stageTime_ = time_;
    evaluate();
    for (std::size_t i = 0; i < P_.nOwned; ++i)
    {
        if (model_.density == densityMode::summation && P_.kind[i] == fluidKind) P_.rho[i] = P_.rhop[i];
        if (isBuffer(P_.kind[i]))
        {
            P_.rho[i] = P_.rhop[i];
            P_.ux[i] = P_.uxp[i]; P_.uy[i] = P_.uyp[i]; P_.uz[i] = P_.uzp[i];
            P_.ax[i] = P_.ay[i] = P_.az[i] = 0;
        }
    }
    P_.truncateToOwned();
    computeStatistics();
}

void sphSolver::step(scalar dt)
{
    predict(dt);
    stageTime_ = time_ + 0.5*dt;
    evaluate();
    P_.truncateToOwned();
    measureCost();
    correct(dt);
    // the characteristic outlets' reference velocity relaxes toward the buffer's
    // mean extrapolated u_n (a serial sum in index order: independent of threads)
    if (hasBuffers_)
    {
        const auto& obs = model_.openBoundaries;
        const int nW = int(model_.walls.size());
        std::vector<scalar> sum(uRef_.size(), 0), cnt(uRef_.size(), 0);
        std::vector<keyedTerm> terms;
        for (std::size_t i = 0; i < P_.nOwned; ++i)
            if (P_.kind[i] == outletKind)
            {
                const auto& ob = obs[P_.patch[i] - nW];
                const std::size_t k = ob.binOffset + std::size_t(ob.binOf(Vec3(P_.xp[i], P_.yp[i], P_.zp[i])));
                terms.push_back({P_.id[i], std::int32_t(k), 0, mirrorUn_[i]});
            }
        // in id order over all ranks: the same bits on any rank count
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
    time_ += dt;
    afterStep();
    computeStatistics();
}

// ---------------------------------------------------------------- evaluation

void sphSolver::evaluate()
{
    dispatch([&](auto kern) { evaluateT(kern); });
}

template<class K, int D>
void sphSolver::densityStage(const boundKernel<K, D>& kern)
{
    // cell sort, periodic ghosts, neighbour lists with the density, and the
    // open-boundary buffers' state: what both the evaluation and the output need
    cells_.sortOwned(P_);
    stats_.nGhost = label(cells_.makeGhosts(P_));
    stats_.nRemoteGhosts = label(cells_.nRemoteGhosts());
    buildListsAndDensity(kern);
    stats_.nPairs = cells_.nPairs();
    cells_.updateGhosts(P_.rhop, P_.V, P_.p, P_.uxp, P_.uyp, P_.uzp);
    if (hasBuffers_)
    {
        bufferPass(kern);
        cells_.updateGhosts(P_.rhop, P_.V, P_.p, P_.uxp, P_.uyp, P_.uzp);
    }
}

template<class K, int D>
void sphSolver::evaluateT(const boundKernel<K, D>& kern)
{
    densityStage(kern);
    if (model_.surfaceTension.on || model_.interfaceBlending)
    {
        interfacePass(kern);
        cells_.updateGhosts(nx_, ny_, nz_, dist_);
        if (model_.surfaceTension.on) curvaturePass(kern);
    }
    wallPass(kern);
    // the wall particles' density too: the HuAdams pressure term reads it from their images
    cells_.updateGhosts(P_.p, P_.rhop, P_.uxp, P_.uyp, P_.uzp);
    forcePass(kern);
}

template<class K, int D>
void sphSolver::interfacePass(const boundKernel<K, D>& kern)
{
    // grad c by Adami et al. (2010, Eq. 14-15), (1/V_a) sum (V_a^2 + V_b^2) c~_ab grad W
    // over the fluid neighbours, as the gradient of the other phase's colour (the
    // negative of a's own); the density weighting puts the force on the heavy side
    // (twice the gradient there, none on a light side of a large density ratio, so
    // that the integral across the interface stays 1). Also the distance to the
    // interface, min |r_ab| - dx/2 over other-phase neighbours, in [0, 3h].
    particleFields& P = P_;
    const std::size_t nAll = P.size(), n = P.nOwned;
    for (auto* v : {&gcx_, &gcy_, &gcz_, &nx_, &ny_, &nz_, &kappa_, &sigma_}) v->assign(nAll, 0);
    const scalar band = 3*model_.h;
    dist_.assign(nAll, band);
    const scalar threshold = model_.surfaceTension.threshold/model_.h;
    const auto& sig = model_.surfaceTension.sigma;
    const bool st = model_.surfaceTension.on;
    // fluid and buffer particles (the buffers' normals complete the fluid's
    // curvature at an open boundary); 'fluid neighbours' include the buffers
    #pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < n; ++a)
    {
        if (P.kind[a] == wallKind) continue;
        const std::uint32_t* nb = cells_.begin(a);
        const scalar* Fv = cells_.values(a);
        const std::size_t mF = cells_.nFluidNeighbours(a);
        const int pa = P.phase[a];
        const scalar Va = P.V[a], rhoa = P.rhop[a];
        scalar gx = 0, gy = 0, gz = 0, r2min = 1e300, sw = 0, sws = 0;
        for (std::size_t j = 0; j < mF; ++j)
        {
            const std::uint32_t b = nb[j];
            const int pb = P.phase[b];
            const scalar dx = P.xp[a] - P.xp[b], dy = P.yp[a] - P.yp[b], dz = D == 3 ? P.zp[a] - P.zp[b] : 0;
            // Adami's c~_ab = (rho_b c_a + rho_a c_b)/(rho_a + rho_b) with c = 1 in a's phase:
            // 1 for a neighbour of the same phase, rho_b/(rho_a + rho_b) for another
            const scalar ct = pb == pa ? scalar(1) : P.rhop[b]/(rhoa + P.rhop[b]);
            const scalar w = (Va*Va + P.V[b]*P.V[b])*ct*Fv[j];
            gx += w*dx; gy += w*dy; gz += w*dz;
            if (pb == pa) continue;
            r2min = std::min(r2min, dx*dx + dy*dy + dz*dz);
            if (st) { sw += std::abs(w); sws += std::abs(w)*sig[pa][pb]; }
        }
        if (r2min < 1e299) dist_[a] = std::clamp(std::sqrt(r2min) - 0.5*model_.dx, scalar(0), band);
        // that is the gradient of a's own colour; the convention here is the gradient
        // of the other phase's, pointing away from a's phase
        gx /= -Va; gy /= -Va; gz /= -Va;
        gcx_[a] = gx; gcy_[a] = gy; gcz_[a] = gz;
        sigma_[a] = sw > 0 ? sws/sw : 0;
        const scalar g = std::sqrt(gx*gx + gy*gy + gz*gz);
        if (st && g > threshold) { nx_[a] = gx/g; ny_[a] = gy/g; nz_[a] = gz/g; }
    }
    if (!st) return;

    // Normals from the colour gradient smoothed by a kernel average (each neighbour's
    // gradient read in a's convention): the raw gradient of the sharp colour carries
    // the staircase of a lattice interface, whose divergence biases the curvature
    // (tests/unit/testSurfaceTension.C). The force keeps the raw gradient.
    // smoothing buffers kept between steps (no allocation per evaluation)
    auto& [sx, sy, sz, ox, oy, oz] = smooth_;
    sx.assign(gcx_.begin(), gcx_.end()); sy.assign(gcy_.begin(), gcy_.end()); sz.assign(gcz_.begin(), gcz_.end());
    for (auto* v : {&ox, &oy, &oz}) v->resize(nAll);
    for (int pass = 0; pass < model_.surfaceTension.normalSmoothing; ++pass)
    {
        cells_.updateGhosts(sx, sy, sz);
        std::fill(ox.begin(), ox.end(), 0);
        std::fill(oy.begin(), oy.end(), 0);
        std::fill(oz.begin(), oz.end(), 0);
        const scalar W0 = kern.W0();
        #pragma omp parallel for schedule(dynamic, 256)
        for (std::size_t a = 0; a < n; ++a)
        {
            if (P.kind[a] == wallKind || (nx_[a] == 0 && ny_[a] == 0 && nz_[a] == 0)) continue;
            const std::uint32_t* nb = cells_.begin(a);
            const std::size_t mF = cells_.nFluidNeighbours(a);
            scalar wx = W0*sx[a], wy = W0*sy[a], wz = W0*sz[a];
            for (std::size_t j = 0; j < mF; ++j)
            {
                const std::uint32_t b = nb[j];
                const scalar dx = P.xp[a] - P.xp[b], dy = P.yp[a] - P.yp[b], dz = D == 3 ? P.zp[a] - P.zp[b] : 0;
                const scalar w = kern.W(std::sqrt(dx*dx + dy*dy + dz*dz))*(P.phase[b] == P.phase[a] ? 1 : -1);
                wx += w*sx[b]; wy += w*sy[b]; wz += w*sz[b];
            }
            ox[a] = wx; oy[a] = wy; oz[a] = wz;
        }
        sx.swap(ox); sy.swap(oy); sz.swap(oz);
    }
    if (model_.surfaceTension.normalSmoothing > 0)
        for (std::size_t a = 0; a < n; ++a)
        {
            if (nx_[a] == 0 && ny_[a] == 0 && nz_[a] == 0) continue;
            const scalar g = std::sqrt(sx[a]*sx[a] + sy[a]*sy[a] + sz[a]*sz[a]);
            if (g > 0) { nx_[a] = sx[a]/g; ny_[a] = sy[a]/g; nz_[a] = sz[a]/g; }
        }
}

template<class K, int D>
void sphSolver::curvaturePass(const boundKernel<K, D>&)
{
    // kappa = -div n by the reproducing divergence of Adami et al. (2010, Eq. 20)
    // over the neighbours with a significant colour gradient: with n_b read in a's
    // convention (flipped for a neighbour of another phase, whose colour is the
    // complement), div n = N sum (n_a - n_b).grad W V_b / sum r_ab.grad W V_b ... with
    // the sign of sum_b (f_b - f_a) grad W V_b = +grad f.
    particleFields& P = P_;
    const std::size_t n = P.nOwned;
    const bool corrected = model_.surfaceTension.correctedCurvature;
    #pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < n; ++a)
    {
        if (P.kind[a] == wallKind || (nx_[a] == 0 && ny_[a] == 0 && nz_[a] == 0)) continue;
        const std::uint32_t* nb = cells_.begin(a);
        const scalar* Fv = cells_.values(a);
        const std::size_t mF = cells_.nFluidNeighbours(a);
        const int pa = P.phase[a];
        scalar num = 0, den = 0;
        // for the corrected form: M = sum V F r (x) r, G = sum V F (n_a - n_b) (x) r
        scalar M[3][3] = {}, G[3][3] = {};
        for (std::size_t j = 0; j < mF; ++j)
        {
            const std::uint32_t b = nb[j];
            if (nx_[b] == 0 && ny_[b] == 0 && nz_[b] == 0) continue;
            const scalar sb = P.phase[b] == pa ? 1 : -1;
            const scalar dx = P.xp[a] - P.xp[b], dy = P.yp[a] - P.yp[b], dz = D == 3 ? P.zp[a] - P.zp[b] : 0;
            const scalar FV = Fv[j]*P.V[b];
            const scalar dn[3] = {nx_[a] - sb*nx_[b], ny_[a] - sb*ny_[b], nz_[a] - sb*nz_[b]};
            const scalar r[3] = {dx, dy, dz};
            num += (dn[0]*dx + dn[1]*dy + dn[2]*dz)*FV;
            den += (dx*dx + dy*dy + dz*dz)*FV;
            if (corrected)
                for (int i = 0; i < D; ++i)
                    for (int k = 0; k < D; ++k) { M[i][k] += FV*r[i]*r[k]; G[i][k] += FV*dn[i]*r[k]; }
        }
        // sum (n_a - n_b).grad W V = -div n (times the normalisation), sum r.grad W V = -N
        kappa_[a] = den != 0 ? -D*num/den : 0;
        if (corrected)
        {
            // grad n = G M^-1 (first-order consistent on any neighbour set); div n = tr(G M^-1)
            scalar Mi[3][3] = {};
            if (invertSymmetric<D>(M, Mi))
            {
                scalar divn = 0;
                for (int i = 0; i < D; ++i) for (int k = 0; k < D; ++k) divn += G[i][k]*Mi[k][i];
                kappa_[a] = -divn;
            }
        }
    }
}

template<class K, int D>
void sphSolver::buildListsAndDensity(const boundKernel<K, D>& kern)
{
    // One kernel evaluation per pair, while the lists are built: a fluid owner sums
    // W (summation density) and keeps F (grad W = F r_ab) for the force pass; a wall
    // owner keeps W for its extrapolation.
    const bool summation = model_.density == densityMode::summation;
    const scalar W0 = kern.W0();
    particleFields& P = P_;
    const auto& phases = model_.phases;
    cells_.buildNeighbourLists(P,
        [&](std::size_t) { return W0; },
        [&](scalar& sumW, std::size_t a, const scalar* __restrict r2, scalar* __restrict out, std::size_t m)
        {
            // a wall keeps W (its extrapolation), a fluid particle grad W's factor F
            // the sum in 8 fixed lanes combined in a fixed tree: the same bits for
            // the same list whatever the vectoriser or the buffers' alignment
            const bool wall = P.kind[a] == wallKind;
            scalar lane[8] = {0, 0, 0, 0, 0, 0, 0, 0};
            std::size_t k = 0;
            for (; k + 8 <= m; k += 8)
            {
                #pragma omp simd
                for (int j = 0; j < 8; ++j)
                {
                    scalar W, F;
                    kern.WF(std::sqrt(r2[k + j]), W, F);
                    out[k + j] = wall ? W : F;
                    lane[j] += W;
                }
            }
            for (int j = 0; k < m; ++k, ++j)
            {
                scalar W, F;
                kern.WF(std::sqrt(r2[k]), W, F);
                out[k] = wall ? W : F;
                lane[j] += W;
            }
            sumW += ((lane[0] + lane[1]) + (lane[2] + lane[3])) + ((lane[4] + lane[5]) + (lane[6] + lane[7]));
        },
        [&](std::size_t a, scalar sumW)
        {
            if (isBuffer(P.kind[a])) { P.V[a] = P.m[a]/P.rhop[a]; return; }   // bufferPass sets p and rho
            if (P.kind[a] != fluidKind) return;
            if (summation)
            {
                P.V[a] = 1/sumW;
                P.rhop[a] = P.m[a]*sumW;
            }
            else P.V[a] = P.m[a]/P.rhop[a];
            const phaseModel& ph = phases[P.phase[a]];
            P.p[a] = std::max(ph.eos.p(P.rhop[a]), ph.pMin);
        });
}

template<class K, int D>
bool sphSolver::mirrorValues(const boundKernel<K, D>& kern, const Vec3& xm, const scalar (&d)[3], int nf,
                             bool firstOrder, scalar (&out)[4]) const
{
    const particleFields& P = P_;
    openBoundary::mirrorSums<D> ms;
    cells_.forEachNear(xm.x, xm.y, xm.z, [&](std::uint32_t a, scalar r2)
    {
        if (P.kind[a] != fluidKind) return;
        scalar W, F;
        kern.WF(std::sqrt(r2), W, F);
        const scalar r[3] = {P.xp[a] - xm.x, P.yp[a] - xm.y, D == 3 ? P.zp[a] - xm.z : scalar(0)};
        const scalar f[4] = {P.p[a], P.uxp[a], P.uyp[a], P.uzp[a]};
        ms.add(P.V[a], W, F, r, f, nf);
    });
    out[0] = out[1] = out[2] = out[3] = 0;
    return ms.extrapolate(d, out, nf, firstOrder);
}

template<class K, int D>
void sphSolver::bufferPass(const boundKernel<K, D>& kern)
{
    // Each buffer particle b takes what it does not prescribe from the fluid at its
    // mirror point x_m = x_b - 2 s n, extrapolated to x_b to first order
    // (openBoundary::mirrorSums). Inlet: velocity prescribed, pressure extrapolated
    // (or prescribed). Outlet: velocity extrapolated, pressure prescribed (with the
    // characteristic correction by default).
    // In parallel, a mirror point in another rank's box is evaluated there (the
    // halo is one support deep, the mirror point up to two buffer depths away):
    // a request (x_m, d, nf, order) goes to the owner of x_m, which replies with
    // the extrapolated values, computed over the same particles in the same order.
    particleFields& P = P_;
    const auto& obs = model_.openBoundaries;
    const int nW = int(model_.walls.size());
    const std::size_t n = P.nOwned;
    const scalar t = stageTime_;
    mirrorUn_.assign(n, 0);
    std::vector<std::array<scalar, 4>> outOf(n);
    std::vector<std::uint8_t> anyOf(n, 0);
    const bool par = Pstream::parRun();
    const int me = Pstream::myProcNo();
    std::vector<std::vector<char>> request(par ? Pstream::nProcs() : 0);
    std::vector<std::vector<std::uint32_t>> requested(request.size());
    for (std::size_t b = 0; b < n; ++b)
    {
        const std::int32_t kb = P.kind[b];
        if (!isBuffer(kb) || !par) continue;
        const openBoundaryPatch& ob = obs[P.patch[b] - nW];
        const Vec3 xb(P.xp[b], P.yp[b], P.zp[b]);
        const Vec3 xm = xb - (2*ob.fp.s(xb))*ob.fp.normal;
        const int q = cells_.ownerOf(xm.x, xm.y, xm.z);
        if (q == me) continue;
        const scalar rec[8] = {xm.x, xm.y, xm.z, xb.x - xm.x, xb.y - xm.y, xb.z - xm.z,
                               scalar(kb == inletKind ? 1 : 4), scalar(ob.firstOrder ? 1 : 0)};
        for (scalar v : rec) putBytes(request[q], v);
        requested[q].push_back(std::uint32_t(b));
        anyOf[b] = 2;                       // answered remotely
    }
    label nRequests = 0;
    if (par)
    {
        const auto asked = Pstream::allToAllBytes(request);
        std::vector<std::vector<char>> reply(asked.size());
        for (std::size_t q = 0; q < asked.size(); ++q)
        {
            const std::size_t nr = asked[q].size()/(8*sizeof(scalar));
            const scalar* r = reinterpret_cast<const scalar*>(asked[q].data());
            reply[q].resize(nr*5*sizeof(scalar));
            scalar* w = reinterpret_cast<scalar*>(reply[q].data());
            #pragma omp parallel for schedule(dynamic, 16)
            for (std::size_t k = 0; k < nr; ++k)
            {
                const scalar* rk = r + 8*k;
                const scalar d[3] = {rk[3], rk[4], rk[5]};
                scalar out[4];
                const bool any = mirrorValues(kern, Vec3(rk[0], rk[1], rk[2]), d, int(rk[6]), rk[7] > 0, out);
                w[5*k] = any ? 1 : 0;
                for (int j = 0; j < 4; ++j) w[5*k + 1 + j] = out[j];
            }
        }
        const auto answered = Pstream::allToAllBytes(reply);
        for (std::size_t q = 0; q < answered.size(); ++q)
        {
            const scalar* r = reinterpret_cast<const scalar*>(answered[q].data());
            for (std::size_t k = 0; k < requested[q].size(); ++k)
            {
                const std::uint32_t b = requested[q][k];
                anyOf[b] = r[5*k] > 0 ? 3 : 2;
                for (int j = 0; j < 4; ++j) outOf[b][j] = r[5*k + 1 + j];
            }
            nRequests += label(requested[q].size());
        }
    }
    mirrorRequests_ += nRequests;          // summed over the ranks with the statistics

    #pragma omp parallel for schedule(dynamic, 64)
    for (std::size_t b = 0; b < n; ++b)
    {
        const std::int32_t kb = P.kind[b];
        if (!isBuffer(kb)) continue;
        const openBoundaryPatch& ob = obs[P.patch[b] - nW];
        const phaseModel& ph = model_.phases[P.phase[b]];
        const Vec3 nrm = ob.fp.normal;
        const Vec3 xb(P.xp[b], P.yp[b], P.zp[b]);
        const Vec3 xm = xb - (2*ob.fp.s(xb))*nrm;
        const int nf = kb == inletKind ? 1 : 4;
        const scalar d[3] = {xb.x - xm.x, xb.y - xm.y, xb.z - xm.z};
        scalar out[4] = {0, 0, 0, 0};
        bool any;
        if (anyOf[b] >= 2)
        {
            any = anyOf[b] == 3;
            for (int j = 0; j < 4; ++j) out[j] = outOf[b][j];
        }
        else any = mirrorValues(kern, xm, d, nf, ob.firstOrder, out);
        scalar p;
        if (kb == inletKind)
        {
            const Vec3 u = ob.profile->velocity(xb, t, inletFactor(ob, t));
            P.uxp[b] = u.x; P.uyp[b] = u.y; P.uzp[b] = D == 3 ? u.z : scalar(0);
            p = ob.pressurePrescribed ? ob.pressure.value(t) : (any ? out[0] : ph.eos.p(P.rho[b]));
        }
        else
        {
            const scalar pOut = ob.pressure.value(t);
            Vec3 u = any ? Vec3(out[1], out[2], out[3]) : Vec3(P.ux[b], P.uy[b], P.uz[b]);
            const scalar un = dot(u, nrm);
            mirrorUn_[b] = un;
            p = pOut;
            const scalar uRef = uRef_[ob.binOffset + std::size_t(ob.binOf(xb))];
            if (ob.treatment == openBoundaryPatch::outletTreatment::characteristic && any && !std::isnan(uRef))
            {
                scalar unB;
                openBoundary::characteristicOutlet(out[0], un, pOut, uRef, ph.eos.rho0, ph.eos.c, p, unB);
                u += (unB - un)*nrm;
            }
            P.uxp[b] = u.x; P.uyp[b] = u.y; P.uzp[b] = D == 3 ? u.z : scalar(0);
        }
        p = std::max(p, ph.pMin);
        P.p[b] = p;
        P.rhop[b] = ph.eos.rho(p);
        P.V[b] = P.m[b]/P.rhop[b];
    }
}

template<class K, int D>
void sphSolver::wallPass(const boundKernel<K, D>&)
{
    const Vec3 g = model_.g;
    const Vec3 zero;
    particleFields& P = P_;
    const taitEoS& eos0 = model_.phases[0].eos;
    pairLoopStored<D>(cells_, P, particleKind::wall,
        [&](std::size_t) { return wallSums(); },
        [&](wallSums& sums, std::size_t, std::uint32_t f, scalar dx, scalar dy, scalar dz, scalar, scalar W)
        {
            // wall lists hold fluid neighbours only; (dx, dy, dz) = r_w - r_f
            sums.add(W, P.p[f], P.rhop[f], Vec3(dx, dy, dz), Vec3(P.uxp[f], P.uyp[f], P.uzp[f]));
        },
        [&](std::size_t w, const wallSums& sums)
        {
            P.p[w] = sums.pressure(g, zero);
            const Vec3 uw = sums.noSlipVelocity(zero);
            P.uxp[w] = uw.x; P.uyp[w] = uw.y; P.uzp[w] = uw.z;
            P.rhop[w] = eos0.rho(P.p[w]);    // for output only
        });
}

template<class K, int D>
void sphSolver::forcePass(const boundKernel<K, D>&)
{
    // The neighbour data the force loop reads, packed per particle (one or two
    // cache lines per neighbour instead of one per field); for walls 'nu' holds
    // 1 for no-slip and 0 for free-slip.
    particleFields& P = P_;
    const std::size_t nAll = P.size();
    const bool blending = model_.interfaceBlending;
    const scalar inv3h = 1/(3*model_.h);
    pack_.resize(nAll);
    std::vector<scalar> wallNoSlip(model_.walls.size(), 1);
    for (std::size_t i = 0; i < model_.walls.size(); ++i)
        wallNoSlip[i] = model_.walls[i].type == wallBoundary::noSlip ? 1 : 0;
    #pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nAll; ++i)
    {
        const bool fluid = P.kind[i] != wallKind;   // buffers: their phase's nu
        pack_[i] = {P.xp[i], P.yp[i], P.zp[i], P.uxp[i], P.uyp[i], P.uzp[i], P.p[i], P.V[i], P.rhop[i],
                    fluid ? nuOf_[P.phase[i]] : (P.patch[i] >= 0 ? wallNoSlip[P.patch[i]] : 1),
                    blending ? dist_[i] : scalar(0), scalar(P.phase[i])};
    }

    nearWall_.assign(P.nOwned, 0);
    stranded_.assign(P.nOwned, 0);
    const bool visc = model_.viscosity;
    const bool continuity = model_.density == densityMode::continuity;
    const bool diffusion = continuity && model_.diffusion != densityDiffusion::none;
    const bool fourtakas = model_.diffusion == densityDiffusion::fourtakas;
    // a model filled in code may leave K unset: the paper's continuum value then
    const scalar Kv = model_.clearyK > 0 ? model_.clearyK : pairTerms::clearyK(D);
    const scalar eta2 = 0.01*model_.h*model_.h;
    const Vec3 g = model_.g;
    const bool huAdams = model_.pressureForce == "HuAdams";
    const bool surfaceTension = model_.surfaceTension.on;
    const scalar diffBase = 2*model_.delta*model_.h;
    const bool shifting = model_.shifting.on;
    if (shifting) gradC_.assign(3*P.nOwned, 0);
    const packedState* __restrict pk = pack_.data();
    const std::size_t n = P.nOwned;

    // dynamic: walls and fluid differ in cost; each particle's sum is its own, so the
    // result does not depend on the schedule
    #pragma omp parallel for schedule(dynamic, 256)
    for (std::size_t a = 0; a < n; ++a)
    {
        if (P.kind[a] != fluidKind) continue;
        const packedState A = pk[a];
        const taitEoS& eos = model_.phases[P.phase[a]].eos;
        const scalar diffCoeff = diffBase*eos.c;
        const std::uint32_t* nb = cells_.begin(a);
        const scalar* Fv = cells_.values(a);
        const std::size_t m = std::size_t(cells_.end(a) - nb), mF = cells_.nFluidNeighbours(a);
        scalar fx = 0, fy = 0, fz = 0, dr = 0, cx = 0, cy = 0, cz = 0;
        label sameFluid = 0;

        // One body for both segments of a's list, each branch-free: the fluid
        // neighbours (pressure, viscosity, continuity, density diffusion), then the
        // walls (pressure, no-slip viscosity with B.nu = 1 no-slip / 0 free-slip,
        // continuity).
        const scalar muWall = A.rho*A.nu;
        auto segment = [&](std::size_t j0, std::size_t j1, auto fluidTag)
        {
            constexpr bool fluidB = decltype(fluidTag)::value;
            for (std::size_t j = j0; j < j1; ++j)
            {
                const packedState& B = pk[nb[j]];
                const scalar F = Fv[j];
                const scalar dx = A.x - B.x, dy = A.y - B.y, dz = D == 3 ? A.z - B.z : scalar(0);
                const scalar r2 = dx*dx + dy*dy + dz*dz;
                const scalar VaVb = A.V*B.V;
                scalar s = huAdams ? pairTerms::pressureHuAdams(A.V, B.V, A.rho, B.rho, A.p, B.p, F)
                         : (fluidB && blending)
                               ? pairTerms::pressureBlended(VaVb, A.p, B.p, A.dist, B.dist, inv3h, F)
                               : pairTerms::pressure(VaVb, A.p, B.p, F);
                const scalar uabr = (A.ux - B.ux)*dx + (A.uy - B.uy)*dy + (D == 3 ? (A.uz - B.uz)*dz : scalar(0));
                if (visc)
                {
                    const scalar mu = fluidB ? pairTerms::meanViscosity(A.rho, B.rho, A.nu, B.nu) : muWall*B.nu;
                    s += pairTerms::viscous(Kv, VaVb, mu, uabr, r2, eta2, F);
                }
                fx += s*dx; fy += s*dy; fz += s*dz;
                if (shifting) { const scalar c = B.V*F; cx += c*dx; cy += c*dy; cz += c*dz; }
                if (fluidB) sameFluid += B.phase == A.phase;
                if (continuity)
                {
                    dr += pairTerms::continuity(A.rho, B.V, uabr, F);
                    // delta-SPH within a phase only: across an interface the density jump is physical
                    if (fluidB && diffusion && B.phase == A.phase)
                    {
                        scalar drho = B.rho - A.rho;
                        // hydrostatic density difference between b and a: p_b - p_a = rho0 g.(r_b - r_a)
                        if (fourtakas) drho -= eos.hydrostaticDensityDifference(-eos.rho0*(g.x*dx + g.y*dy + g.z*dz));
                        dr += pairTerms::densityDiffusion(diffCoeff, B.V, drho, F);
                    }
                }
            }
        };
        segment(0, mF, std::true_type{});
        segment(mF, m, std::false_type{});
        const scalar invM = 1/P.m[a];
        scalar stx = 0, sty = 0, stz = 0;   // surface tension: sigma kappa grad c / rho
        if (surfaceTension)
        {
            const scalar f = sigma_[a]*kappa_[a]/A.rho;
            stx = f*gcx_[a]; sty = f*gcy_[a]; stz = f*gcz_[a];
        }
        P.ax[a] = fx*invM + g.x + stx;
        P.ay[a] = fy*invM + g.y + sty;
        P.az[a] = D == 3 ? fz*invM + g.z + stz : scalar(0);
        P.drho[a] = continuity ? dr : 0;
        nearWall_[a] = m > mF;
        stranded_[a] = mF > 0 && sameFluid == 0;
        if (shifting) { gradC_[3*a] = cx; gradC_[3*a + 1] = cy; gradC_[3*a + 2] = cz; }
    }
}

// ---------------------------------------------------------------- after a step

void sphSolver::afterStep()
{
    const std::size_t n = P_.nOwned;
    const domainBox& box = model_.domain;
    const int dim = model_.dim;
    std::vector<std::uint8_t> remove(n, 0);
    label nRemove = 0, nInside = 0, nThrough = 0, nLeft = 0;
    std::vector<keyedTerm> events;          // mass-counter increments, applied in id order
    stepStatistics::leaver first;           // the lowest id that left, while leavingDomain is stop
    sourceOf_.clear();
    for (std::size_t i = 0; i < n; ++i)
    {
        // fluid and outlet buffers move freely; inlet buffers are prescribed
        if (P_.kind[i] != fluidKind && P_.kind[i] != outletKind) continue;
        // a non-finite state is a blow-up, never a particle to remove: it stays, and
        // computeStatistics counts it (the run stops in checkStability)
        if (!std::isfinite(P_.x[i] + P_.y[i] + P_.z[i])) continue;
        scalar* pos[3] = {&P_.x[i], &P_.y[i], &P_.z[i]};
        int face = -1;
        for (int d = 0; d < dim; ++d)
        {
            scalar& v = *pos[d];
            const scalar L = box.max[d] - box.min[d];
            if (box.periodic[d])
            {
                if (v < box.min[d]) { v += L; if (v >= box.max[d]) v = box.min[d]; }   // min - tiny + L rounds to max
                else if (v >= box.max[d]) v -= L;
            }
            else if (!(v >= box.min[d] && v <= box.max[d]) && face < 0)
            {
                face = 2*d + (v > box.max[d]);
            }
        }
        if (face >= 0 && !model_.blowUp.removeLeaving && P_.kind[i] == fluidKind)
        {
            // a closed case: the particle went through a wall; it stays, the run stops
            ++nLeft;
            if (first.id < 0 || P_.id[i] < first.id)
                first = {P_.id[i], P_.phase[i], face, P_.x[i], P_.y[i], P_.z[i], P_.ux[i], P_.uy[i], P_.uz[i]};
            continue;
        }
        remove[i] = face >= 0;
        if (remove[i]) events.push_back({P_.id[i], P_.phase[i], evLost, P_.m[i]});
        nRemove += remove[i];
        if (!remove[i] && P_.kind[i] == fluidKind && i < nearWall_.size() && nearWall_[i])
        {
            const Vec3 r(P_.x[i], P_.y[i], P_.z[i]);
            scalar depth = 0;   // how far inside the deepest wall it is
            for (const auto& w : model_.walls) depth = std::max(depth, -w.solid->distance(r));
            if (depth > 0) ++nInside;
            if (depth > 0.5*model_.dx) ++nThrough;
        }
    }
    {
        std::vector<long long> c{nRemove, nInside, nThrough, nLeft};
        Pstream::reduceSum(c);
        nRemove = label(c[0]); nInside = label(c[1]); nThrough = label(c[2]); nLeft = label(c[3]);
    }
    stats_.nLeftStep = nLeft;
    if (nLeft)
    {
        // the lowest id over all ranks, for the message
        stats_.firstLeaver = {};
        for (const auto& l : Pstream::allGather(std::vector<stepStatistics::leaver>{first}))
            if (l.id >= 0 && (stats_.firstLeaver.id < 0 || l.id < stats_.firstLeaver.id)) stats_.firstLeaver = l;
    }
    stats_.nInsideWalls = nInside;
    stats_.nThroughWallLayer = nThrough;
    stats_.nWallCrossingsTotal += nInside;
    stats_.nThroughWallLayerTotal += nThrough;
    stats_.nEscapedTotal += nRemove;
    if (hasBuffers_) openBoundaryEvents(remove, events);   // may append particles and mark deletions
    else
    {
        std::vector<scalar> lost(model_.phases.size(), 0);
        orderedSum(events, lost);
        for (std::size_t k = 0; k < lost.size(); ++k) counters_.lost[k] += lost[k];
    }
    std::size_t nDel = 0;
    for (std::uint8_t r : remove) nDel += r;
    // new particles (inlets) cost what their sources do
    for (std::size_t i = cost_.size(); i < P_.nOwned; ++i) cost_.push_back(cost_.empty() ? 1 : cost_[sourceOf_[i - n]]);
    if (nDel)
    {
        std::vector<std::uint32_t> keep;
        keep.reserve(P_.nOwned - nDel);
        for (std::size_t i = 0; i < P_.nOwned; ++i) if (i >= remove.size() || !remove[i]) keep.push_back(std::uint32_t(i));
        P_.permute(keep);
        P_.resize(keep.size());
        P_.nOwned = keep.size();
        // per-particle results of the last evaluation follow their particles:
        // the cost weights (load balance) and the stranded flags (statistics)
        auto follow = [&](auto& v)
        {
            std::remove_reference_t<decltype(v)> kept(keep.size());
            for (std::size_t k = 0; k < keep.size(); ++k) if (keep[k] < v.size()) kept[k] = v[keep[k]];
            v.swap(kept);
        };
        follow(cost_);
        follow(stranded_);
    }
}

void sphSolver::openBoundaryEvents(std::vector<std::uint8_t>& remove, std::vector<keyedTerm>& events)
{
    // After the corrector, at the new positions:
    //   inlet buffer with s >= 0           -> fluid; a new buffer particle (new id)
    //                                         one buffer depth upstream
    //   fluid in an outlet's buffer        -> outlet buffer
    //   outlet buffer with s >= depth      -> deleted (outflow)
    //   outlet buffer back upstream (s < 0)   -> fluid (one that drifts sideways
    //                                         past the footprint stays a buffer
    //                                         particle: it would be inside a wall)
    // The mass counters take the events of all ranks in (id, event) order, and
    // the new particles get their ids in (patch, id) order of the crossings of
    // all ranks: the same in every run, with any number of threads or ranks.
    const auto& obs = model_.openBoundaries;
    const int nW = int(model_.walls.size());
    const std::size_t n = P_.nOwned;
    const std::size_t nPh = model_.phases.size();
    const scalar tol = 1e-9*model_.dx;
    std::vector<std::uint32_t> crossed;
    label backflow = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
        if (remove[i]) continue;
        const std::int32_t k = P_.kind[i];
        const Vec3 r(P_.x[i], P_.y[i], P_.z[i]);
        if (k == inletKind)
        {
            if (obs[P_.patch[i] - nW].fp.s(r) >= 0) crossed.push_back(std::uint32_t(i));
        }
        else if (k == fluidKind)
        {
            for (std::size_t o = 0; o < obs.size(); ++o)
            {
                const auto& ob = obs[o];
                const scalar s = ob.fp.s(r);
                if (ob.isInlet())
                {
                    // backflow: fluid gone back into an inlet's buffer overlaps its particles
                    if (s < 0 && s > -ob.depth && ob.fp.inside(r, tol)) ++backflow;
                    continue;
                }
                if (s >= 0 && s < ob.depth && ob.fp.inside(r, tol))
                {
                    P_.kind[i] = outletKind;
                    P_.patch[i] = nW + int(o);
                    events.push_back({P_.id[i], std::int32_t(o*nPh) + P_.phase[i], evToOutlet, P_.m[i]});
                    break;
                }
            }
        }
        else if (k == outletKind)
        {
            const int o = P_.patch[i] - nW;
            const auto& ob = obs[o];
            const scalar s = ob.fp.s(r);
            if (s >= ob.depth)
            {
                remove[i] = 1;
                events.push_back({P_.id[i], std::int32_t(o*nPh) + P_.phase[i], evOut, P_.m[i]});
            }
            else if (s < 0)
            {
                P_.kind[i] = fluidKind;
                events.push_back({P_.id[i], std::int32_t(o*nPh) + P_.phase[i], evToOutlet, -P_.m[i]});
            }
        }
    }
    stats_.nInletBackflow = label(Pstream::reduceSum((long long)backflow));
    for (std::uint32_t i : crossed)
        events.push_back({P_.id[i], std::int32_t((P_.patch[i] - nW)*nPh) + P_.phase[i], evIn, P_.m[i]});
    // every rank's events, in (id, event) order
    std::vector<std::pair<std::int32_t, label>> crossings;   // (patch, id) of all ranks
    for (const keyedTerm& e : gatherInOrder(events))
    {
        const std::size_t o = std::size_t(e.bin)/nPh, ph = std::size_t(e.bin)%nPh;
        if (e.type == evLost) counters_.lost[std::size_t(e.bin)] += e.v;
        else if (e.type == evToOutlet) counters_.toOutlet[o][ph] += e.v;
        else if (e.type == evOut) counters_.out[o][ph] += e.v;
        else
        {
            counters_.in[o][ph] += e.v;
            crossings.push_back({std::int32_t(o), e.id});
        }
    }
    std::sort(crossings.begin(), crossings.end());
    for (std::uint32_t i : crossed)
    {
        const int o = P_.patch[i] - nW;
        const auto& ob = obs[o];
        const std::size_t k = std::size_t(std::lower_bound(crossings.begin(), crossings.end(),
                                                           std::make_pair(std::int32_t(o), P_.id[i])) - crossings.begin());
        const std::size_t j = P_.appendCopy(i);
        sourceOf_.push_back(i);
        P_.kind[i] = fluidKind;            // keeps id, phase, velocity, density; patch tags its origin
        P_.id[j] = nextId_ + label(k);
        Vec3 r(P_.x[j], P_.y[j], P_.z[j]);
        do r -= ob.depth*ob.fp.normal; while (ob.fp.s(r) >= 0);
        P_.x[j] = r.x; P_.y[j] = r.y; P_.z[j] = r.z;
        const Vec3 u = ob.profile->velocity(r, time_, inletFactor(ob, time_));
        P_.ux[j] = u.x; P_.uy[j] = u.y; P_.uz[j] = model_.dim == 3 ? u.z : scalar(0);
        P_.ax[j] = P_.ay[j] = P_.az[j] = 0;
        P_.drho[j] = 0;
    }
    nextId_ += label(crossings.size());
    P_.nOwned = P_.size();
}

void sphSolver::computeStatistics()
{
    const std::size_t n = P_.nOwned;
    label nF = 0, nW = 0, nBad = 0, nIn = 0, nOut = 0;
    long long firstBad = std::numeric_limits<long long>::max();     // the lowest id of a bad state
    scalar maxU2 = 0, maxA2 = 0, ke = 0, minR = 1e300, maxR = -1e300, maxMa = 0;
    #pragma omp parallel for reduction(+ : nF, nW, ke, nBad, nIn, nOut) reduction(max : maxU2, maxA2, maxR, maxMa) \
        reduction(min : minR, firstBad)
    for (std::size_t i = 0; i < n; ++i)
    {
        if (P_.kind[i] == wallKind) { ++nW; continue; }
        if (P_.kind[i] == inletKind) { ++nIn; continue; }
        if (P_.kind[i] == outletKind)
        {
            // an outlet buffer particle moves freely: a non-finite one is a blow-up too
            ++nOut;
            if (!std::isfinite(P_.x[i] + P_.y[i] + P_.z[i] + P_.ux[i] + P_.uy[i] + P_.uz[i]))
            {
                ++nBad;
                firstBad = std::min<long long>(firstBad, P_.id[i]);
            }
            continue;
        }
        if (P_.kind[i] != fluidKind) continue;
        ++nF;
        const scalar u2 = P_.ux[i]*P_.ux[i] + P_.uy[i]*P_.uy[i] + P_.uz[i]*P_.uz[i];
        const scalar a2 = P_.ax[i]*P_.ax[i] + P_.ay[i]*P_.ay[i] + P_.az[i]*P_.az[i];
        const scalar rr = P_.rho[i]/model_.phases[P_.phase[i]].eos.rho0;
        if (!std::isfinite(u2 + a2 + rr + P_.m[i] + P_.x[i] + P_.y[i] + P_.z[i]) || !(rr > 0) || !(P_.m[i] > 0))
        {
            ++nBad;
            firstBad = std::min<long long>(firstBad, P_.id[i]);
            continue;
        }
        maxU2 = std::max(maxU2, u2);
        maxA2 = std::max(maxA2, a2);
        maxMa = std::max(maxMa, std::sqrt(u2)/cOf_[P_.phase[i]]);
        ke += 0.5*P_.m[i]*u2;
        minR = std::min(minR, rr);
        maxR = std::max(maxR, rr);
    }
    const std::size_t nPh = model_.phases.size();
    std::vector<long long> cnt(9 + 2*nPh, 0);
    cnt[0] = nF; cnt[1] = nW; cnt[2] = nBad; cnt[3] = nIn; cnt[4] = nOut;
    cnt[5] = stats_.nGhost; cnt[6] = (long long)stats_.nPairs; cnt[7 + 2*nPh] = stats_.nRemoteGhosts;
    cnt[8 + 2*nPh] = mirrorRequests_;
    mirrorRequests_ = 0;
    std::vector<double> ext(6 + nPh, 0);    // extrema: reduced together below
    for (std::size_t i = 0; i < n; ++i)
    {
        if (P_.kind[i] != fluidKind) continue;
        ++cnt[7 + P_.phase[i]];
        if (i < stranded_.size() && stranded_[i]) ++cnt[7 + nPh + P_.phase[i]];
        const scalar u2 = P_.ux[i]*P_.ux[i] + P_.uy[i]*P_.uy[i] + P_.uz[i]*P_.uz[i];
        if (std::isfinite(u2)) ext[6 + P_.phase[i]] = std::max(ext[6 + P_.phase[i]], u2);
    }
    // over all ranks: counts exactly, extrema exactly, the kinetic energy (a
    // logged figure) in MPI's order
    Pstream::reduceSum(cnt);
    ext[0] = maxU2; ext[1] = maxA2; ext[2] = maxR; ext[3] = maxMa; ext[4] = -minR;
    ext[5] = nBad ? -double(firstBad) : -1e300;     // the lowest id, as a max
    Pstream::reduceMax(ext);
    stats_.maxUOfPhase.assign(nPh, 0);
    for (std::size_t k = 0; k < nPh; ++k) stats_.maxUOfPhase[k] = std::sqrt(ext[6 + k]);
    stats_.firstNonFinite = ext[5] > -1e300 ? label(-ext[5]) : -1;
    maxU2 = ext[0]; maxA2 = ext[1]; maxR = ext[2]; maxMa = ext[3]; minR = -ext[4];
    ke = Pstream::reduceSumLog(ke);
    nF = label(cnt[0]);
    stats_.nFluid = nF; stats_.nWall = label(cnt[1]); stats_.nNonFinite = label(cnt[2]);
    stats_.nInletBuffer = label(cnt[3]); stats_.nOutletBuffer = label(cnt[4]);
    stats_.nGhost = label(cnt[5]); stats_.nPairs = std::size_t(cnt[6]);
    stats_.nRemoteGhosts = label(cnt[7 + 2*nPh]);
    stats_.nMirrorRequestsTotal += label(cnt[8 + 2*nPh]);
    stats_.nStranded.assign(nPh, 0);
    stats_.nOfPhase.assign(nPh, 0);
    for (std::size_t k = 0; k < nPh; ++k)
    {
        stats_.nOfPhase[k] = label(cnt[7 + k]);
        stats_.nStranded[k] = label(cnt[7 + nPh + k]);
    }
    stats_.maxU = std::sqrt(maxU2); stats_.maxA = std::sqrt(maxA2);
    stats_.kineticEnergy = ke;
    stats_.minRho = nF ? minR : 1; stats_.maxRho = nF ? maxR : 1;
    stats_.maxMach = maxMa;
}

label sphSolver::fastestParticle() const
{
    label found = -1;
    for (std::size_t i = 0; i < P_.nOwned && found < 0; ++i)
        if (P_.kind[i] == fluidKind
            && std::sqrt(P_.ux[i]*P_.ux[i] + P_.uy[i]*P_.uy[i] + P_.uz[i]*P_.uz[i])/cOf_[P_.phase[i]] == stats_.maxMach)
            found = P_.id[i];
    return label(Pstream::reduceMax(double(found)));
}

void sphSolver::checkStability(scalar dtStable, scalar dtReference, const std::string& lastWrite) const
{
    const auto& bu = model_.blowUp;
    const std::string restart = "The last complete time is " + lastWrite + " (written before the blow-up, "
        "intact): restart from it (startFrom latestTime) after the change.";
    if (stats_.nNonFinite)
        fatalError(msg() << stats_.nNonFinite << " fluid particles (the first: id " << stats_.firstNonFinite
                   << ") have a NaN, infinite or non-positive state (position, velocity, acceleration, density "
                   "or mass) at time " << time_ << ": the run has blown up. Reduce C1..C4 or maxDeltaT in "
                   "system/sphSchemes, check the speeds of sound and gravity in constant/ against the flow "
                   "(c >= 10 |u|max), and the start file. " << restart, "sphSolver::checkStability");
    if (stats_.nLeftStep)
    {
        const auto& l = stats_.firstLeaver;
        static const char* faces[6] = {"x min", "x max", "y min", "y max", "z min", "z max"};
        const scalar u = std::sqrt(l.ux*l.ux + l.uy*l.uy + l.uz*l.uz);
        fatalError(msg() << stats_.nLeftStep << " fluid particles left the domain box at time " << time_
                   << " (the first: id " << l.id << " of phase " << model_.phases[std::size_t(l.phase)].name
                   << ", through the " << faces[l.face] << " face at (" << l.x << " " << l.y << " " << l.z
                   << ") with |u| = " << u << ", Mach " << u/cOf_[std::size_t(l.phase)] << "). The case has no "
                   "outlet, so a particle can only leave through a wall: the walls leak (too few layers, a gap in "
                   "the geometry) or the run is blowing up. Check the walls in system/sphSetParticlesDict and reduce "
                   "C1..C4 or maxDeltaT in system/sphSchemes; if the scene is open and particles may leave, set "
                   "blowUp { leavingDomain remove; } in system/sphSchemes. " << restart, "sphSolver::checkStability");
    }
    if (stats_.maxMach > bu.maxMach)
        fatalError(msg() << "Particle " << fastestParticle() << " moves at Mach " << stats_.maxMach
                   << " (|u|/c of its phase), above blowUp.maxMach " << bu.maxMach << " of system/sphSchemes: "
                   "the weakly-compressible model does not hold, the run is blowing up. Raise the phase's c in "
                   "constant/phaseProperties (c >= 10 |u|max) or reduce C1..C4. " << restart,
                   "sphSolver::checkStability");
    if (model_.phases.size() > 1)
        for (std::size_t k = 0; k < stats_.nStranded.size(); ++k)
            if (stats_.nOfPhase[k] > 0 && stats_.nStranded[k] > bu.maxStrandedFraction*stats_.nOfPhase[k])
                fatalError(msg() << stats_.nStranded[k] << " of the " << stats_.nOfPhase[k] << " particles of phase "
                           << model_.phases[k].name << " are stranded in another phase (no neighbour of their own "
                           "phase within the kernel support), above blowUp.maxStrandedFraction "
                           << bu.maxStrandedFraction << " of system/sphSchemes: the phases are interpenetrating, "
                           "the interface has broken down. For large density ratios use 'density continuity' in "
                           "constant/phaseProperties and a speed of sound of the light phase with rho c^2 well above "
                           "the heavy phase's pressure scale (see docs/stabilityMatrix.md); raise the threshold only "
                           "for a spray whose droplets are meant to be single particles. " << restart,
                           "sphSolver::checkStability");
    if (dtStable < bu.deltaTCollapse*dtReference)
        fatalError(msg() << "The stable time step has collapsed to " << dtStable << ", "
                   << dtStable/dtReference << " of its value " << dtReference << " at the start of the run "
                   "(blowUp.deltaTCollapse " << bu.deltaTCollapse << " in system/sphSchemes): a particle is "
                   "being accelerated without bound (max|a| = " << stats_.maxA << "). Reduce C1..C4, or check "
                   "the walls and the initial state. " << restart, "sphSolver::checkStability");
}

void sphSolver::updateOutputFields()
{
    // density (summation), pressure and wall values at the current, not the
    // predicted, state; the state itself is not touched
    const std::size_t n = P_.nOwned;
    for (std::size_t i = 0; i < n; ++i)
    {
        P_.xp[i] = P_.x[i]; P_.yp[i] = P_.y[i]; P_.zp[i] = P_.z[i];
        if (P_.kind[i] == wallKind) continue;
        P_.rhop[i] = P_.rho[i];
        P_.uxp[i] = P_.ux[i]; P_.uyp[i] = P_.uy[i]; P_.uzp[i] = P_.uz[i];
    }
    // buffers: their pressure at the current state, for output; velocities and
    // density (state) stay as they are
    stageTime_ = time_;
    dispatch([&](auto kern)
    {
        densityStage(kern);
        wallPass(kern);
    });
    if (model_.density == densityMode::summation)
        for (std::size_t i = 0; i < P_.nOwned; ++i) if (P_.kind[i] == fluidKind) P_.rho[i] = P_.rhop[i];
    P_.truncateToOwned();
}


} // namespace sph
