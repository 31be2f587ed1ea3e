#include "functionObject.H"
#include "error.H"
#include "Pstream.H"
#include "runTime.H"

#include <algorithm>
#include <chrono>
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
        ++nRows_;
        lastStepWritten_ = s.timeIndex;
    }
}

bool functionObject::writesAtStart(const runState& s) const
{
    if (s.postProcess || writeControl_ != "timeStep") return true;
    return s.timeIndex % label(std::llround(writeInterval_)) == 0;
}

void functionObject::writeStartRow(const runState& s)
{
    if (!writesAtStart(s)) return;
    write(s);
    ++nRows_;
    // the first step after a start never repeats the start's row
    lastStepWritten_ = s.timeIndex;
}

std::ofstream& functionObject::openFile(const runState& s, const std::string& file, const std::string& startTimeName)
{
    file_.close();
    file_ = openStream(s, file, startTimeName);
    startWriteClock(s);
    return file_;
}

void functionObject::startWriteClock(const runState& s)
{
    // runTime writes at multiples of the interval from the start time
    nextWrite_ = s.time + (writeControl_ == "runTime" ? writeInterval_ : 0);
}

std::ofstream functionObject::openStream(const runState& s, const std::string& file,
                                         const std::string& startTimeName) const
{
    std::ofstream f;
    // the file on the master only (other ranks get a stream that discards what is written to it)
    if (!Pstream::master()) { f.setstate(std::ios::badbit); return f; }
    const fs::path dir = s.caseDir / "postProcessing" / name_ / startTimeName;
    fs::create_directories(dir);
    // a new start time directory per run; rerunning from the same start time replaces its file
    f.open(dir / file, std::ios::out | std::ios::trunc);
    if (!f) fatalError("cannot open " + (dir / file).string() + " for writing", "functionObject");
    f.precision(10);
    return f;
}

std::vector<word> functionObject::types()
{
    return functionObjectTable::table().names();
}

std::unique_ptr<functionObject> functionObject::New(const word& name, const dictionary& d)
{
    return functionObjectTable::New(d, "type", name, d);
}

functionObjectList::functionObjectList(const dictionary& controlDict, const std::vector<word>& select)
{
    const dictionary* fo = controlDict.findDict("functions");
    if (!select.empty())
    {
        const std::vector<word> valid = fo ? fo->toc() : std::vector<word>{};
        if (!fo)
            fatalIOError("-func selects function objects but " + controlDict.name() + " has no 'functions' "
                         "dictionary: add functions { <name> { type ...; } }, or give -dict a file that has one",
                         controlDict.location(), "functions");
        for (const word& name : select)
            if (!fo->isDict(name))
                fatalIOError("Unknown function object '" + name + "' (-func): not a dictionary of 'functions'",
                             fo->location(), fo->scopedKey(name), valid);
    }
    if (!fo) return;
    for (const word& name : fo->toc())
    {
        const dictionary& d = fo->subDict(name);
        if (!select.empty())
        {
            if (std::find(select.begin(), select.end(), name) == select.end()) continue;
        }
        else if (d.found("enabled") && !readSwitch(valueString(d.lookupEntry("enabled")))) continue;
        objects_.push_back(functionObject::New(name, d));
    }
    seconds_.assign(objects_.size(), 0);
    calls_.assign(objects_.size(), 0);
}

template<class Fn>
void functionObjectList::timed(std::size_t k, Fn&& fn)
{
    const auto t0 = std::chrono::steady_clock::now();
    fn(*objects_[k]);
    seconds_[k] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++calls_[k];
}

void functionObjectList::start(const runState& s)
{
    for (auto& f : objects_) f->check(s);
    for (std::size_t k = 0; k < objects_.size(); ++k) timed(k, [&](functionObject& f) { f.start(s); });
}

void functionObjectList::afterStep(const runState& s, bool isWriteTime)
{
    for (std::size_t k = 0; k < objects_.size(); ++k) timed(k, [&](functionObject& f) { f.afterStep(s, isWriteTime); });
}

void functionObjectList::postProcessTime(const runState& s)
{
    for (std::size_t k = 0; k < objects_.size(); ++k) timed(k, [&](functionObject& f) { f.postProcessTime(s); });
}

void functionObjectList::reportTiming(std::ostream& os) const
{
    for (std::size_t k = 0; k < objects_.size(); ++k)
        os << "functionObject " << objects_[k]->name() << ": " << calls_[k] << " calls, " << objects_[k]->nRows()
           << " rows, " << seconds_[k] << " s\n";
}

} // namespace sph
