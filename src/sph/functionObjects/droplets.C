#include "droplets.H"
#include "error.H"
#include "Pstream.H"
#include "runTime.H"

namespace sph
{

//- type droplets; in controlDict's functions
const functionObjectTable::add<droplets> addDroplets("droplets");

droplets::droplets(const word& name, const dictionary& d)
    : functionObject(name, d)
{
    // every rank reads the same dictionary: one message
    Pstream::everyRank([&]
    {
        d.checkKeys({"type", "writeControl", "writeInterval", "enabled", "phase", "connectionDistance",
                     "minParticles", "intactLength"});
        options_ = dropletOptions::read(d, true);
    });
}

void droplets::check(const runState& s)
{
    // every rank checks the same names: one message, nothing written before it
    Pstream::everyRank([&] { options_.resolve(s.model); });
}

void droplets::start(const runState& s)
{
    const std::string startName = runTime::timeName(s.time, 10);
    dir_ = s.caseDir / "postProcessing" / name_ / startName;
    std::ofstream& f = openFile(s, "droplets.dat", startName);
    const dropletOptions& o = options_;
    f << "# Droplets of phase " << o.phaseName << ": clusters of >= " << o.minParticles
      << " particles connected within " << o.connectionDistance << " dx (" << o.connectionDistance*s.model.dx
      << " m); the tables: droplets_<timeIndex>.h5\n";
    if (o.intact)
        f << "# intactLength: extent along (" << o.axis.x << ' ' << o.axis.y << ' ' << o.axis.z
          << ") of the largest droplet touching " << (o.patch >= 0 ? "patch " + o.patchName : std::string("the region"))
          << "\n";
    f << "# volume [" << (s.model.dim == 2 ? "m2 per unit depth" : "m3") << "] of the droplets\n"
      << "# Time\ttimeIndex\tnDroplets\tnDismissed\tdismissedParticles\tvolume\tintactLength" << std::endl;
    writeStartRow(s);
}

void droplets::write(const runState& s)
{
    const dropletFrame fr = labelDroplets(s, options_);
    if (!Pstream::master()) return;
    writeDropletTable(dir_ / ("droplets_" + std::to_string(s.timeIndex) + ".h5"), s, options_, fr);
    file_ << s.time << '\t' << s.timeIndex << '\t' << fr.rows.size() << '\t' << fr.nDismissed << '\t'
          << fr.nDismissedParticles << '\t' << fr.volume() << '\t' << fr.intactLength() << std::endl;
}

} // namespace sph
