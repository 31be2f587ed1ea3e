#include "functionObject.H"
#include "error.H"
#include "droplets.H"
#include "openBoundaryFlux.H"
#include "sliceStatistics.H"
#include "Pstream.H"
#include "runTime.H"

#include <cmath>

namespace sph
{

namespace fs = std::filesystem;

functionObject::functionObject(const word& name, const dictionary& d)
    : name_(name)
{
    writeControl_ = d.getWord("writeControl", {"timeStep", "writeTime", "runTime"}, "timeStep");
    writeInterval_ = d.getOrDefault<scalar>("writeInterval", 1);
    if (!(writeInterval_ > 0))
        fatalIOError("writeInterval must be positive", d.location("writeInterval"), d.scopedKey("writeInterval"));
    if (writeControl_ == "timeStep" && std::abs(writeInterval_ - std::round(writeInterval_)) > 1e-12)
        fatalIOError("writeInterval counts time steps with writeControl timeStep: give a whole number",
                     d.location("writeInterval"), d.scopedKey("writeInterval"));
}

void functionObject::afterStep(const runState& s, bool isWriteTime)
{
    bool now = false;
    if (writeControl_ == "timeStep") now = s.timeIndex % label(std::llround(writeInterval_)) == 0;
    else if (writeControl_ == "writeTime") now = isWriteTime;
    else if (s.time >= nextWrite_*(1 - 1e-12))
    {
        now = true;
        while (nextWrite_ <= s.time*(1 + 1e-12)) nextWrite_ += writeInterval_;
    }
    if (now && s.timeIndex != lastStepWritten_)
    {
        write(s);
        lastStepWritten_ = s.timeIndex;
    }
}

std::ofstream& functionObject::openFile(const runState& s, const std::string& file, const std::string& startTimeName)
{
    file_.close();
    // nextWrite_ on every rank; the file on the master only (other ranks get a
    // stream that discards what is written to it)
    nextWrite_ = s.time + (writeControl_ == "runTime" ? writeInterval_ : 0);
    if (!Pstream::master()) { file_.setstate(std::ios::badbit); return file_; }
    const fs::path dir = s.caseDir / "postProcessing" / name_ / startTimeName;
    fs::create_directories(dir);
    // a new start time directory per run; rerunning from the same start time replaces its file
    file_.open(dir / file, std::ios::out | std::ios::trunc);
    if (!file_) fatalError("cannot open " + (dir / file).string() + " for writing", "functionObject");
    file_.precision(10);
    // runTime writes at multiples of the interval from the start time
    nextWrite_ = s.time + (writeControl_ == "runTime" ? writeInterval_ : 0);
    return file_;
}

std::vector<word> functionObject::types() { return {"openBoundaryFlux", "droplets", "sliceStatistics"}; }

std::unique_ptr<functionObject> functionObject::New(const word& name, const dictionary& d)
{
    const word type = d.getWord("type", types());
    if (type == "openBoundaryFlux") return std::make_unique<openBoundaryFlux>(name, d);
    if (type == "droplets") return std::make_unique<droplets>(name, d);
    if (type == "sliceStatistics") return std::make_unique<sliceStatistics>(name, d);
    fatalIOError("Unknown function object type " + type, d.location("type"), d.scopedKey("type"), types());
}

functionObjectList::functionObjectList(const dictionary& controlDict)
{
    const dictionary* fo = controlDict.findDict("functions");
    if (!fo) return;
    for (const word& name : fo->toc())
    {
        const dictionary& d = fo->subDict(name);
        if (d.found("enabled") && !readSwitch(valueString(d.lookupEntry("enabled")))) continue;
        objects_.push_back(functionObject::New(name, d));
    }
}

} // namespace sph
