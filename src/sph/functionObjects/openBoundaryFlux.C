#include "openBoundaryFlux.H"
#include "Pstream.H"
#include "error.H"
#include "runTime.H"

#include <iostream>

namespace sph
{

//- type openBoundaryFlux; in controlDict's functions
const functionObjectTable::add<openBoundaryFlux> addOpenBoundaryFlux("openBoundaryFlux");

openBoundaryFlux::openBoundaryFlux(const word& name, const dictionary& d)
    : functionObject(name, d)
{
    d.checkKeys({"type", "writeControl", "writeInterval", "enabled"});
}

openBoundaryFlux::totals openBoundaryFlux::measure(const runState& s) const
{
    totals t;
    const std::size_t nP = s.model.phases.size();
    t.M.assign(nP, 0);
    t.N.assign(nP, 0);
    for (std::size_t i = 0; i < s.P.nOwned; ++i)
    {
        if (s.P.kind[i] != std::int32_t(particleKind::fluid)) continue;
        t.M[s.P.phase[i]] += s.P.m[i];
        t.N[s.P.phase[i]] += 1;
    }
    // over all ranks: N exactly; M in MPI's order (a monitor: round-off may
    // differ between rank counts)
    for (std::size_t k = 0; k < nP; ++k)
    {
        t.M[k] = Pstream::reduceSumLog(t.M[k]);
        t.N[k] = scalar(Pstream::reduceSum((long long)t.N[k]));
    }
    return t;
}

void openBoundaryFlux::start(const runState& s)
{
    const auto& obs = s.model.openBoundaries;
    if (obs.empty())
        warning(std::cout, "function object " + name_ + " (openBoundaryFlux): the case has no open boundaries "
                "(openBoundaries in system/sphSetParticlesDict); it writes the mass per phase only");
    std::ofstream& f = openFile(s, "massFlow.dat", runTime::timeName(s.time, 10));
    f << "# Open-boundary mass flow [kg/s" << (s.model.dim == 2 ? " per unit depth" : "") << "], mean since the "
      << "previous row; M [kg] and N of the fluid particles per phase\n"
      << "# balance = M(t) - M(t0) - integral of (in - out - lost): zero to round-off by the bookkeeping\n";
    for (const auto& ob : obs)
        f << "# patch " << ob.name << (ob.isInlet() ? " inlet, phase " + s.model.phases[ob.phase].name : std::string(" outlet"))
          << ", area " << ob.fp.area() << "\n";
    f << "# Time";
    for (const auto& ob : obs)
        if (ob.isInlet()) f << "\tin_" << ob.name << "\tprescribed_" << ob.name;
    for (const auto& ob : obs)
        if (!ob.isInlet()) for (const auto& ph : s.model.phases) f << "\tout_" << ob.name << "_" << ph.name;
    for (const auto& ph : s.model.phases) f << "\tlost_" << ph.name;
    for (const auto& ph : s.model.phases) f << "\tM_" << ph.name << "\tN_" << ph.name << "\tbalance_" << ph.name;
    f << std::endl;
    // a set-up state (sphSetParticles) carries no counters yet: all zero
    const openBoundaryState L = openBoundaryState::of(obs, s.model.phases.size());
    lastState_ = s.boundaryState.size() == L.size() ? s.boundaryState : std::vector<double>(L.size(), 0.0);
    state0_ = lastState_;
    lastTime_ = s.time;
    M0_ = measure(s).M;
}

void openBoundaryFlux::write(const runState& s)
{
    const auto& obs = s.model.openBoundaries;
    const openBoundaryState L = openBoundaryState::of(obs, s.model.phases.size());
    const scalar dt = s.time - lastTime_;
    const bool haveState = L.nB > 0 && s.boundaryState.size() == L.size();
    auto rate = [&](std::size_t k) { return haveState && dt > 0 ? (s.boundaryState[k] - lastState_[k])/dt : 0.0; };
    auto since0 = [&](std::size_t k) { return haveState && state0_.size() == L.size() ? s.boundaryState[k] - state0_[k] : 0.0; };
    std::ofstream& f = file_;
    f << s.time;
    for (std::size_t b = 0; b < L.nB; ++b)
    {
        const auto& ob = obs[b];
        if (!ob.isInlet()) continue;
        const scalar prescribed = s.model.phases[ob.phase].eos.rho0*ob.ramp.value(s.time)*ob.profile->mean()*ob.fp.area();
        f << '\t' << rate(L.in(b, ob.phase)) << '\t' << prescribed;
    }
    for (std::size_t b = 0; b < L.nB; ++b)
        if (!obs[b].isInlet()) for (std::size_t p = 0; p < L.nP; ++p) f << '\t' << rate(L.toOutlet(b, p));
    for (std::size_t p = 0; p < L.nP; ++p) f << '\t' << (L.nB ? rate(L.lost(p)) : 0.0);
    const totals t = measure(s);
    for (std::size_t p = 0; p < L.nP; ++p)
    {
        scalar net = 0;
        for (std::size_t b = 0; b < L.nB; ++b) net += since0(L.in(b, p)) - since0(L.toOutlet(b, p));
        if (L.nB) net -= since0(L.lost(p));
        f << '\t' << t.M[p] << '\t' << t.N[p] << '\t' << (t.M[p] - M0_[p] - net);
    }
    f << std::endl;
    lastState_ = s.boundaryState;
    lastTime_ = s.time;
}

} // namespace sph
