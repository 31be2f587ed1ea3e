#include "openBoundary.H"
#include "error.H"
#include "sphModel.H"

#include <cmath>

namespace sph
{

std::vector<openBoundaryPatch> readOpenBoundaries(const dictionary& setup, const sphModel& model,
                                                  const std::filesystem::path& caseDir)
{
    std::vector<openBoundaryPatch> out;
    const dictionary* obs = setup.findDict("openBoundaries");
    if (!obs) return out;
    std::vector<word> phaseNames;
    for (const auto& ph : model.phases) phaseNames.push_back(ph.name);

    // the kernel support in layers; with surface tension the fluid at the marker
    // depends on buffer normals (colour gradient, smoothing passes, curvature)
    const int supportLayers = int(std::ceil(model.R/model.dx - 1e-9));
    const int autoLayers = model.surfaceTension.on
                         ? supportLayers*(2 + model.surfaceTension.normalSmoothing) : supportLayers;

    for (const word& name : obs->toc())
    {
        const dictionary& d = obs->subDict(name);
        openBoundaryPatch p;
        p.name = name;
        if (model.wallIndex(name) >= 0)
            fatalIOError("open boundary '" + name + "' has the name of a wall: patch names must be unique",
                         d.location(), d.scope());
        const word type = d.getWord("type", {"inlet", "outlet"});
        p.kind = type == "inlet" ? openBoundaryPatch::kindType::inlet : openBoundaryPatch::kindType::outlet;
        if (p.isInlet())
            d.checkKeys({"type", "phase", "geometry", "layers", "pressure", "profile", "ramp", "extrapolation"});
        else
            d.checkKeys({"type", "geometry", "layers", "pressure", "nonReflecting", "relaxTime", "extrapolation"});
        p.firstOrder = d.getWord("extrapolation", {"zerothOrder", "firstOrder"},
                                 p.isInlet() ? "zerothOrder" : "firstOrder") == "firstOrder";
        p.fp = patchFootprint::read(d.subDict("geometry"), model.dim);

        auto isWord = [&](const word& key, const word& w)
        {
            const entry* e = d.findEntry(key);
            return e && !e->isDict() && e->tokens().size() == 1 && e->tokens()[0].type == token::Type::word
                && e->tokens()[0].text == w;
        };
        // layers: auto or an integer >= the support
        p.layers = autoLayers;
        if (d.found("layers") && !isWord("layers", "auto"))
        {
            p.layers = d.get<int>("layers");
            if (p.layers < supportLayers)
                fatalIOError(msg() << "layers " << p.layers << " is fewer than the " << supportLayers
                             << " lattice layers of the kernel support (R = " << model.R << ", dx = " << model.dx
                             << "): the fluid at the marker would see a truncated kernel. Use 'layers auto' or at "
                             "least " << supportLayers, d.location("layers"), d.scopedKey("layers"));
        }
        p.depth = p.layers*model.dx;

        if (p.isInlet())
        {
            p.phase = model.phaseIndex(d.getWord("phase", phaseNames));
            p.ramp = function1::read(d, "ramp", 1);
            if (!d.found("pressure") || isWord("pressure", "extrapolated")) p.pressurePrescribed = false;
            else
            {
                p.pressurePrescribed = true;
                p.pressure = function1::read(d, "pressure", 0);
            }
            const phaseModel& ph = model.phases[p.phase];
            p.profile = std::make_shared<inletProfile>(inletProfile::read(d.subDict("profile"), p.fp, ph.nu, caseDir));
        }
        else
        {
            p.pressure = function1::read(d, "pressure", 0);
            p.treatment = d.getWord("nonReflecting", {"characteristic", "none"}, "characteristic") == "none"
                        ? openBoundaryPatch::outletTreatment::none : openBoundaryPatch::outletTreatment::characteristic;
            scalar cMax = 0;
            for (const auto& ph : model.phases) cMax = std::max(cMax, ph.eos.c);
            p.relaxTime = 100*p.depth/cMax;
            if (d.found("relaxTime") && !isWord("relaxTime", "auto"))
            {
                p.relaxTime = d.get<scalar>("relaxTime");
                if (!(p.relaxTime > 0))
                    fatalIOError("relaxTime must be positive (or auto)", d.location("relaxTime"), d.scopedKey("relaxTime"));
            }
        }

        if (!p.isInlet())
        {
            const auto& f = p.fp;
            using sh = patchFootprint::shape;
            p.binSize = model.dx;
            p.binExtent1 = f.type == sh::rectangle ? f.halfA : (f.type == sh::disc ? f.radius : f.outerRadius);
            p.binExtent2 = f.type == sh::rectangle ? f.halfB : p.binExtent1;
            p.bins1 = std::max(1, int(std::ceil(2*p.binExtent1/model.dx - 1e-9)));
            p.bins2 = model.dim == 3 ? std::max(1, int(std::ceil(2*p.binExtent2/model.dx - 1e-9))) : 1;
        }

        // open boundaries normal to a periodic direction cannot work
        for (int k = 0; k < model.dim; ++k)
            if (model.domain.periodic[k] && std::abs(p.fp.normal[k]) > 1e-6)
                fatalIOError(msg() << "open boundary '" << name << "' has a normal with a component along the periodic "
                             "direction " << "xyz"[k] << ": the buffer would wrap around. Make the normal orthogonal "
                             "to the periodic directions", d.subDict("geometry").location("normal"),
                             d.subDict("geometry").scopedKey("normal"));
        // the whole buffer inside the domain box
        const Vec3 farEnd = p.fp.centre + (p.isInlet() ? -p.depth : p.depth)*p.fp.normal;
        for (int k = 0; k < model.dim; ++k)
            if (!model.domain.periodic[k]
                && (farEnd[k] < model.domain.min[k] - 1e-9*model.dx || farEnd[k] > model.domain.max[k] + 1e-9*model.dx))
                fatalIOError(msg() << "the buffer of open boundary '" << name << "' (" << p.layers << " layers, "
                             << p.depth << " deep) reaches " << "xyz"[k] << " = " << farEnd[k]
                             << ", outside the domain [" << model.domain.min[k] << ", " << model.domain.max[k]
                             << "]: extend the domain in system/sphSetParticlesDict or move the patch",
                             d.location(), d.scope());
        out.push_back(std::move(p));
    }
    std::size_t offset = 0;
    for (auto& p : out)
        if (!p.isInlet()) { p.binOffset = offset; offset += std::size_t(p.nBins()); }
    return out;
}

} // namespace sph
