#include "probeFields.H"
#include "error.H"
#include "runTime.H"

#include <iomanip>
#include <sstream>

namespace sph
{

std::vector<probeField> readProbeFields(const dictionary& d, const sphModel& model)
{
    std::vector<word> valid;
    for (const char* base : {"alpha", "U", "p"})
    {
        if (word(base) != "alpha") valid.push_back(base);
        for (const auto& ph : model.phases) valid.push_back(word(base) + "." + ph.name);
    }
    const std::vector<word> names = d.get<std::vector<word>>("fields");
    if (names.empty())
        fatalIOError("fields is empty: name at least one field", d.location("fields"), d.scopedKey("fields"), valid);
    std::vector<probeField> out;
    for (const word& n : names)
    {
        const auto dot = n.find('.');
        const word base = n.substr(0, dot), phase = dot == word::npos ? word() : n.substr(dot + 1);
        probeField f;
        f.name = n;
        if (base == "alpha") f.what = probeField::kind::alpha;
        else if (base == "U") f.what = probeField::kind::U;
        else if (base == "p") f.what = probeField::kind::p;
        else fatalIOError("Unknown field '" + n + "'", d.location("fields"), d.scopedKey("fields"), valid);
        if (dot != word::npos)
        {
            f.phase = model.phaseIndex(phase);
            if (f.phase < 0)
                fatalIOError("Field '" + n + "': phase '" + phase + "' does not exist (constant/phaseProperties "
                             "phases)", d.location("fields"), d.scopedKey("fields"), valid);
        }
        else if (f.what == probeField::kind::alpha)
            fatalIOError("Field 'alpha' needs a phase: alpha.<phase>", d.location("fields"), d.scopedKey("fields"),
                         valid);
        for (const auto& g : out)
            if (g.name == n)
                fatalIOError("Field '" + n + "' is listed twice", d.location("fields"), d.scopedKey("fields"));
        out.push_back(f);
    }
    return out;
}

groupedSums::groupedSums(std::size_t nSlots, std::vector<double> localBound)
{
    // the quantum must be the same on every rank: an exact max over them
    Pstream::reduceMax(localBound);
    for (double b : localBound) groups_.emplace_back(nSlots, b);
}

groupedSums groupedSums::emptyCopy() const
{
    groupedSums z;
    for (const auto& g : groups_) z.groups_.push_back(g.emptyCopy());
    return z;
}

void groupedSums::add(const groupedSums& o)
{
    for (std::size_t g = 0; g < groups_.size(); ++g) groups_[g].add(o.groups_[g]);
}

void groupedSums::reduce()
{
    for (auto& g : groups_) g.reduce();
}

std::string foamVector(const Vec3& v)
{
    std::ostringstream os;
    os.precision(probePrecision);
    os << '(' << v.x << ' ' << v.y << ' ' << v.z << ')';
    return os.str();
}

void fieldSampler::start(const runState& s)
{
    const std::string startName = runTime::timeName(s.time, 10);
    files_.clear();
    for (const probeField& f : fields_) files_.push_back(openStream(s, f.name, startName));
    startWriteClock(s);
    const std::vector<std::string> header = columnHeader();
    const int w = probeColumnWidth;
    for (auto& f : files_)
    {
        for (const auto& line : header) f << line << '\n';
        // OpenFOAM's layout: '#' and the title right-aligned in w - 1 columns
        f << '#' << std::setw(w - 1) << "Probe";
        for (std::size_t i = 0; i < header.size(); ++i) f << ' ' << std::setw(w) << i;
        f << '\n' << '#' << std::setw(w - 1) << "Time" << std::endl;
    }
    writeStartRow(s);
}

void fieldSampler::write(const runState& s)
{
    const auto values = sample(s);
    const int w = probeColumnWidth;
    for (std::size_t j = 0; j < fields_.size(); ++j)
    {
        std::ofstream& f = files_[j];
        f << std::setw(w) << s.time;
        const bool vector = fields_[j].what == probeField::kind::U;
        for (const Vec3& v : values[j])
        {
            // OpenFOAM's width applies to a vector's '(' only
            f << ' ' << std::setw(w);
            if (vector) f << '(' << v.x << ' ' << v.y << ' ' << v.z << ')';
            else f << v.x;
        }
        f << std::endl;
    }
}

} // namespace sph
