// sph4foam: the open-boundary events after a step (openBoundaryBuffers.H).
#include "openBoundaryBuffers.H"
#include "Pstream.H"

#include <algorithm>

namespace sph
{

namespace
{
constexpr std::int32_t fluidKind = std::int32_t(particleKind::fluid);
constexpr std::int32_t inletKind = std::int32_t(particleKind::inletBuffer);
constexpr std::int32_t outletKind = std::int32_t(particleKind::outletBuffer);
}

void openBoundaryBuffers::events(particleFields& P, std::vector<std::uint8_t>& remove, std::vector<keyedTerm>& events,
                                 label& nextId, std::vector<std::size_t>& sourceOf, scalar time,
                                 label& nInletBackflow)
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
    const std::size_t n = P.nOwned;
    const std::size_t nPh = model_.phases.size();
    const scalar tol = 1e-9*model_.dx;
    std::vector<std::uint32_t> crossed;
    label backflow = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
        if (remove[i]) continue;
        const std::int32_t k = P.kind[i];
        const Vec3 r(P.x[i], P.y[i], P.z[i]);
        if (k == inletKind)
        {
            if (obs[P.patch[i] - nW].fp.s(r) >= 0) crossed.push_back(std::uint32_t(i));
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
                    P.kind[i] = outletKind;
                    P.patch[i] = nW + int(o);
                    events.push_back({P.id[i], std::int32_t(o*nPh) + P.phase[i], evToOutlet, P.m[i]});
                    break;
                }
            }
        }
        else if (k == outletKind)
        {
            const int o = P.patch[i] - nW;
            const auto& ob = obs[o];
            const scalar s = ob.fp.s(r);
            if (s >= ob.depth)
            {
                remove[i] = 1;
                events.push_back({P.id[i], std::int32_t(o*nPh) + P.phase[i], evOut, P.m[i]});
            }
            else if (s < 0)
            {
                P.kind[i] = fluidKind;
                events.push_back({P.id[i], std::int32_t(o*nPh) + P.phase[i], evToOutlet, -P.m[i]});
            }
        }
    }
    nInletBackflow = label(Pstream::reduceSum((long long)backflow));
    for (std::uint32_t i : crossed)
        events.push_back({P.id[i], std::int32_t((P.patch[i] - nW)*nPh) + P.phase[i], evIn, P.m[i]});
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
        const int o = P.patch[i] - nW;
        const auto& ob = obs[o];
        const std::size_t k = std::size_t(std::lower_bound(crossings.begin(), crossings.end(),
                                                           std::make_pair(std::int32_t(o), P.id[i])) - crossings.begin());
        const std::size_t j = P.appendCopy(i);
        sourceOf.push_back(i);
        P.kind[i] = fluidKind;            // keeps id, phase, velocity, density; patch tags its origin
        P.id[j] = nextId + label(k);
        Vec3 r(P.x[j], P.y[j], P.z[j]);
        do r -= ob.depth*ob.fp.normal; while (ob.fp.s(r) >= 0);
        P.x[j] = r.x; P.y[j] = r.y; P.z[j] = r.z;
        const Vec3 u = ob.profile->velocity(r, time, inletFactor(ob, time));
        P.ux[j] = u.x; P.uy[j] = u.y; P.uz[j] = model_.dim == 3 ? u.z : scalar(0);
        P.ax[j] = P.ay[j] = P.az[j] = 0;
        P.drho[j] = 0;
    }
    nextId += label(crossings.size());
    P.nOwned = P.size();
}

} // namespace sph
