#include "sliceStatistics.H"
#include "error.H"
#include "exactSum.H"
#include "Pstream.H"
#include "runTime.H"

#include <algorithm>
#include <cmath>

namespace sph
{

//- type sliceStatistics; in controlDict's functions
const functionObjectTable::add<sliceStatistics> addSliceStatistics("sliceStatistics");

sliceStatistics::sliceStatistics(const word& name, const dictionary& d)
    : functionObject(name, d), dict_(d)
{
    // every rank reads the same dictionary: one message
    Pstream::everyRank([&] { read(d); });
}

void sliceStatistics::read(const dictionary& d)
{
    d.checkKeys({"type", "writeControl", "writeInterval", "enabled", "phase", "connectionDistance",
                 "minParticles", "origin", "axis", "edges", "nSlices", "range", "area"});
    options_ = dropletOptions::read(d, false);
    origin_ = d.getOrDefault<Vec3>("origin", Vec3());
    axis_ = d.get<Vec3>("axis");
    if (!(mag(axis_) > 0) || !std::isfinite(mag(axis_)))
        fatalIOError("axis is the slices' normal: give a non-zero vector, e.g. (0 0 1)", d.location("axis"),
                     d.scopedKey("axis"));
    axis_ = axis_/mag(axis_);
    if (d.found("edges") == d.found("nSlices"))
        fatalIOError("give the slices as 'edges (s0 s1 ...);' or as 'nSlices N; range (sMin sMax);', one of them",
                     d.location(), d.scopedKey(d.found("edges") ? "edges" : "nSlices"));
    if (d.found("edges"))
    {
        edges_ = d.get<std::vector<scalar>>("edges");
        bool increasing = edges_.size() >= 2;
        for (std::size_t k = 1; k < edges_.size(); ++k) increasing = increasing && edges_[k] > edges_[k - 1];
        if (!increasing)
            fatalIOError("edges are the slice boundaries along the axis: give at least two, strictly increasing",
                         d.location("edges"), d.scopedKey("edges"));
    }
    else
    {
        const label n = d.get<label>("nSlices");
        if (n < 1 || n > 100000)
            fatalIOError("nSlices: give a whole number in [1, 100000]", d.location("nSlices"), d.scopedKey("nSlices"));
        const std::vector<scalar> range = d.get<std::vector<scalar>>("range");
        if (range.size() != 2 || !(range[1] > range[0]))
            fatalIOError("range is (sMin sMax) along the axis, sMax > sMin", d.location("range"), d.scopedKey("range"));
        for (label k = 0; k <= n; ++k) edges_.push_back(range[0] + (range[1] - range[0])*scalar(k)/scalar(n));
    }
    area_ = d.getOrDefault<scalar>("area", 0);
    if (d.found("area") && !(area_ > 0))
        fatalIOError("area is a slice's cross-section [m2; 2D: m]: give a positive value", d.location("area"),
                     d.scopedKey("area"));
}

int sliceStatistics::sliceOf(scalar s) const
{
    if (!(s >= edges_.front() && s < edges_.back())) return -1;
    return int(std::upper_bound(edges_.begin(), edges_.end(), s) - edges_.begin()) - 1;
}

void sliceStatistics::check(const runState& s)
{
    Pstream::everyRank([&]
    {
        options_.resolve(s.model);
        if (area_ > 0) return;
        // the domain's cross-section normal to a coordinate axis
        int k = -1, nonZero = 0;
        for (int c = 0; c < 3; ++c) if (axis_[c] != 0) { k = c; ++nonZero; }
        if (nonZero != 1 || (s.model.dim == 2 && k == 2))
            fatalIOError("without area the slice volume is the domain's cross-section times the thickness, which "
                         "needs an axis along x, y (or, 3D, z): give area, or such an axis", dict_.location("axis"),
                         dict_.scopedKey("axis"));
        area_ = 1;
        const Vec3 L = s.model.domain.length();
        for (int c = 0; c < s.model.dim; ++c) if (c != k) area_ *= L[c];
    });
}

void sliceStatistics::start(const runState& s)
{
    std::ofstream& f = openFile(s, "sliceStatistics.dat", runTime::timeName(s.time, 10));
    f << "# Slices of phase " << options_.phaseName << " along (" << axis_.x << ' ' << axis_.y << ' ' << axis_.z
      << ") from (" << origin_.x << ' ' << origin_.y << ' ' << origin_.z << "), cross-section " << area_
      << (s.model.dim == 2 ? " m per unit depth" : " m2") << "; droplets: clusters of >= " << options_.minParticles
      << " particles within " << options_.connectionDistance << " dx\n"
      << "# count: droplets by centre; alpha: liquid volume fraction; SMD [m]: sum d^3/sum d^2; U [m/s]: "
         "volume-weighted droplet velocity\n"
      << "# Time\tslice\tsMin\tsMax\tcount\talpha\tSMD\tUx\tUy\tUz" << std::endl;
    writeStartRow(s);
}

void sliceStatistics::write(const runState& s)
{
    const dropletFrame fr = labelDroplets(s, options_);
    const std::size_t nS = edges_.size() - 1;
    // the phase's volume per slice, exact over the ranks
    const particleFields& P = s.P;
    double vMax = 0;
    auto mine = [&](std::size_t i)
    { return P.kind[i] == std::int32_t(particleKind::fluid) && P.phase[i] == options_.phase; };
    for (std::size_t i = 0; i < P.nOwned; ++i) if (mine(i)) vMax = std::max(vMax, std::abs(P.m[i]/P.rho[i]));
    exactSums volume(nS, Pstream::reduceMax(vMax));
    for (std::size_t i = 0; i < P.nOwned; ++i)
    {
        if (!mine(i)) continue;
        Vec3 x(P.x[i], P.y[i], s.model.dim == 2 ? 0.0 : P.z[i]);
        const int k = sliceOf(dot(x - origin_, axis_));
        if (k >= 0) volume.add(std::size_t(k), P.m[i]/P.rho[i]);
    }
    volume.reduce();
    if (!Pstream::master()) return;
    std::vector<label> count(nS, 0);
    std::vector<scalar> d3(nS, 0), d2(nS, 0), V(nS, 0);
    std::vector<Vec3> VU(nS);
    for (const dropletRow& r : fr.rows)         // in the rows' (smallest id) order
    {
        const int k = sliceOf(dot(r.centre - origin_, axis_));
        if (k < 0) continue;
        ++count[k];
        d3[k] += r.d*r.d*r.d;
        d2[k] += r.d*r.d;
        V[k] += r.V;
        VU[k] += r.V*r.U;
    }
    for (std::size_t k = 0; k < nS; ++k)
    {
        const Vec3 U = count[k] ? VU[k]/V[k] : Vec3();
        file_ << s.time << '\t' << k << '\t' << edges_[k] << '\t' << edges_[k + 1] << '\t' << count[k] << '\t'
              << volume.value(k)/((edges_[k + 1] - edges_[k])*area_) << '\t' << (count[k] ? d3[k]/d2[k] : 0.0)
              << '\t' << U.x << '\t' << U.y << '\t' << U.z << '\n';
    }
    file_.flush();
}

} // namespace sph
