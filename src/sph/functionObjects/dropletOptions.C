// The entries that define the droplets (dropletLabelling.H), checked with
// FOAM FATAL IO errors that name the entry
#include "dropletLabelling.H"
#include "error.H"

#include <cmath>

namespace sph
{

dropletOptions dropletOptions::read(const dictionary& d, bool withIntactLength)
{
    dropletOptions o;
    o.dict_ = d;
    o.phaseName = d.get<word>("phase");
    o.connectionDistance = d.getOrDefault<scalar>("connectionDistance", 1.5);
    if (!(o.connectionDistance > 0) || o.connectionDistance > 100)
        fatalIOError("connectionDistance is the largest distance of two connected particles in units of dx: "
                     "give a value in (0, 100], e.g. 1.5", d.location("connectionDistance"),
                     d.scopedKey("connectionDistance"));
    o.minParticles = d.getOrDefault<label>("minParticles", 5);
    if (o.minParticles < 1)
        fatalIOError("minParticles is the smallest particle count of a droplet: give a whole number >= 1 "
                     "(1 keeps every cluster)", d.location("minParticles"), d.scopedKey("minParticles"));
    if (withIntactLength && d.found("intactLength"))
    {
        const dictionary& il = d.subDict("intactLength");
        il.checkKeys({"patch", "region", "axis"});
        o.intact = true;
        if (il.found("patch") == il.isDict("region"))
            fatalIOError("intactLength needs one of 'patch NAME;' (a wall or open boundary of "
                         "system/sphSetParticlesDict) or 'region { type ...; }' (a geometry), not both",
                         il.location(), il.scopedKey(il.found("patch") ? "patch" : "region"));
        if (il.found("patch")) o.patchName = il.get<word>("patch");
        o.axis = il.get<Vec3>("axis");
        if (!(mag(o.axis) > 0) || !std::isfinite(mag(o.axis)))
            fatalIOError("axis is the direction along which the intact length is measured: give a non-zero "
                         "vector, e.g. (0 0 1)", il.location("axis"), il.scopedKey("axis"));
    }
    return o;
}

void dropletOptions::resolve(const sphModel& model)
{
    phase = model.phaseIndex(phaseName);
    if (phase < 0)
    {
        std::vector<std::string> names;
        for (const auto& ph : model.phases) names.push_back(ph.name);
        fatalIOError("phase '" + phaseName + "' is not a phase of constant/phaseProperties",
                     dict_.location("phase"), dict_.scopedKey("phase"), names);
    }
    // one image per pair across a periodic face (dropletLabelling.H)
    for (int k = 0; k < model.dim; ++k)
        if (model.domain.periodic[k] && 2*connectionDistance*model.dx > model.domain.length()[k])
            fatalIOError(msg() << "connectionDistance " << connectionDistance << " dx = " << connectionDistance*model.dx
                         << " m exceeds half the periodic length " << model.domain.length()[k] << " m in direction "
                         << "xyz"[k] << " of the domain: give at most " << 0.5*model.domain.length()[k]/model.dx,
                         dict_.location("connectionDistance"), dict_.scopedKey("connectionDistance"));
    if (!intact) return;
    const dictionary& il = dict_.subDict("intactLength");
    if (!patchName.empty())
    {
        patch = model.patchIndex(patchName);
        if (patch < 0)
            fatalIOError("patch '" + patchName + "' is not a wall or open boundary of system/sphSetParticlesDict",
                         il.location("patch"), il.scopedKey("patch"), model.patchNames());
    }
    else region = std::shared_ptr<geometry>(geometry::New(il.subDict("region"), model.dim));
}

} // namespace sph
