#include "meshProjection.H"
#include "error.H"
#include "foamFields.H"
#include "particleIO.H"
#include "Pstream.H"
#include "runTime.H"

#include <algorithm>
#include <cmath>
#include <iostream>

namespace sph
{

namespace fs = std::filesystem;

namespace
{

const char* const fn = "meshProjection";

bool sameTime(scalar a, scalar b) { return std::abs(a - b) <= 1e-12*std::max({1.0, std::abs(a), std::abs(b)}); }

//- The SPH case's name of the time directory of t (the one it wrote), else t's general format
std::string timeNameOf(const fs::path& caseDir, scalar t)
{
    for (const auto& [value, name] : listTimes(caseDir))
        if (sameTime(value, t)) return name;
    return runTime::timeName(t, 10);
}

//- Eq. 21: the volume fraction of a cell, its particles' volume over its measure
//  (the kernel's sum is already a fraction: its W carries the 1/h^d)
scalar volumeFraction(scalar particleVolume, scalar cellMeasure, projectionMethod m)
{
    return m == projectionMethod::kernel ? particleVolume : particleVolume/cellMeasure;
}

//- A mass-weighted mean velocity, 0 where there is no mass
Vec3 massMean(const Vec3& momentum, scalar mass) { return mass > 0 ? momentum/mass : Vec3(); }

//- Eq. 22's constant C of a phase: the number of its contributions over the sum of
//  their |U| dt / L_c, so that Omega averages to 1; 0 when nothing moved (then Omega = 1)
scalar omegaScale(scalar count, scalar weightSum) { return weightSum > 0 ? count/weightSum : 0; }

} // namespace


namespace
{

//- sum += f x (sizes from the first; an empty x: a sum not asked for)
template<class T>
void accumulate(std::vector<T>& sum, const std::vector<T>& x, scalar f = 1)
{
    if (sum.empty()) sum.assign(x.size(), T());
    for (std::size_t i = 0; i < x.size(); ++i) sum[i] += f*x[i];
}

} // namespace


void meshProjection::meanSums::add(const projectionSums& s, scalar time)
{
    accumulate(V, s.V); accumulate(N, s.n); accumulate(M, s.M); accumulate(MU, s.MU);
    auto addWeighted = [&](const projectionSums& x, scalar dt)
    {
        accumulate(wV, x.wV, dt); accumulate(wN, x.wn, dt); accumulate(wM, x.wM, dt); accumulate(wMU, x.wMU, dt);
    };
    if (K == 0)
    {
        // the first sample's dt is the second's: wait for it
        first = s;
        pending = true;
    }
    else
    {
        const scalar dt = time - lastTime;
        if (pending) { addWeighted(first, dt); first = projectionSums(); pending = false; }
        addWeighted(s, dt);
    }
    ++K;
    lastTime = time;
}


//- type meshProjection; in controlDict's functions
const functionObjectTable::add<meshProjection> addMeshProjection("meshProjection");

meshProjection::meshProjection(const word& name, const dictionary& d)
    : functionObject(name, d), dict_(d)
{
    Pstream::everyRank([&]()
    {
        d.checkKeys({"type", "writeControl", "writeInterval", "enabled", "meshCase", "phases", "fields", "method",
                     "fieldSuffix", "mean", "axisymmetric"});
        // a projection belongs to the written times unless told otherwise
        if (!d.found("writeControl")) writeControl_ = "writeTime";
        method_ = d.getWord("method", {"deposit", "kernel"}, "deposit") == "kernel" ? projectionMethod::kernel
                                                                                   : projectionMethod::deposit;
        suffix_ = d.getOrDefault<word>("fieldSuffix", "");
        if (d.found("fields"))
        {
            const auto f = d.get<std::vector<word>>("fields");
            for (const word& w : f)
                if (w != "alpha" && w != "U")
                    fatalIOError("Unknown field " + w + " in fields", d.location("fields"), d.scopedKey("fields"),
                                 {"alpha", "U"}, fn);
            if (f.empty())
                fatalIOError("fields is empty: give alpha, U or both", d.location("fields"), d.scopedKey("fields"),
                             {"alpha", "U"}, fn);
            alpha_ = std::find(f.begin(), f.end(), "alpha") != f.end();
            U_ = std::find(f.begin(), f.end(), "U") != f.end();
        }
        if (d.found("phases")) phases_ = d.get<std::vector<word>>("phases");
        if (const dictionary* m = d.findDict("mean"))
        {
            m->checkKeys({"timeStart", "timeEnd"});
            means_ = true;
            timeStart_ = m->getOrDefault<scalar>("timeStart", 0);
            timeEnd_ = m->getOrDefault<scalar>("timeEnd", 1e300);
            if (!(timeEnd_ >= timeStart_))
                fatalIOError(msg() << "timeEnd " << timeEnd_ << " is before timeStart " << timeStart_,
                             m->location("timeEnd"), m->scopedKey("timeEnd"), {}, fn);
        }
        else if (d.found("mean"))
            fatalIOError("mean is a dictionary: mean { timeStart 0; timeEnd 1; }", d.location("mean"),
                         d.scopedKey("mean"), {}, fn);
        if (const dictionary* a = d.findDict("axisymmetric"))
        {
            a->checkKeys({"origin", "axis"});
            axisymmetric_ = true;
            origin_ = a->getOrDefault<Vec3>("origin", Vec3());
            axis_ = a->getOrDefault<Vec3>("axis", Vec3(0, 0, 1));
            if (!(mag(axis_) > 0))
                fatalIOError("axis must be a non-zero vector", a->location("axis"), a->scopedKey("axis"), {}, fn);
            if (method_ == projectionMethod::kernel)
                fatalIOError("The kernel method projects planar cases only: use method deposit with axisymmetric",
                             d.location("method"), d.scopedKey("method"), {"deposit"}, fn);
        }
        else if (d.found("axisymmetric"))
            fatalIOError("axisymmetric is a dictionary: axisymmetric { origin (0 0 0); axis (0 0 1); }",
                         d.location("axisymmetric"), d.scopedKey("axisymmetric"), {}, fn);
    });
}

void meshProjection::start(const runState& s)
{
    Pstream::everyRank([&]()
    {
        meshCase_ = foam::meshCaseDirectory(dict_, s.caseDir).lexically_normal();
        std::vector<word> valid;
        for (const auto& ph : s.model.phases) valid.push_back(ph.name);
        const std::vector<word> chosen = phases_.empty() ? valid : phases_;
        phaseSlot_.assign(s.model.phases.size(), -1);
        slotPhase_.clear();
        for (const word& ph : chosen)
        {
            const int k = s.model.phaseIndex(ph);
            if (k < 0)
                fatalIOError("Unknown phase " + ph + " in phases (constant/phaseProperties lists the phases)",
                             dict_.location("phases"), dict_.scopedKey("phases"), valid, fn);
            if (phaseSlot_[k] >= 0) continue;
            phaseSlot_[k] = int(slotPhase_.size());
            slotPhase_.push_back(ph);
        }
        if (axisymmetric_ && s.model.dim != 3)
            fatalIOError("axisymmetric maps 3D particles to (r, z): this case is 2D (use the planar projection)",
                         dict_.location("axisymmetric"), dict_.scopedKey("axisymmetric"), {}, fn);
        mesh_ = std::make_unique<foam::polyMesh>(meshCase_);
        pm_ = std::make_unique<projectionMesh>(*mesh_, s.model.dim, axisymmetric_, origin_, axis_);
        const word key = dict_.found("meshCase") ? "meshCase" : "type";
        if ((axisymmetric_ || s.model.dim == 2) && !pm_->oneCellThick())
            fatalIOError(msg() << "The mesh of " << meshCase_.string() << " is not one cell thick in z: "
                         << (axisymmetric_ ? "the axisymmetric projection" : "a 2D case") << " projects onto a "
                         "planar mesh (blockMesh with one cell in z, front and back empty)",
                         dict_.location(key), dict_.scopedKey(key), {}, fn);
        if (axisymmetric_)
            for (const Vec3& c : mesh_->cellCentres())
                if (c.x < 0)
                    fatalIOError(msg() << "The mesh of " << meshCase_.string() << " has cells at x < 0: in the "
                                 "axisymmetric projection x is the radius (mesh the half plane x >= 0)",
                                 dict_.location("axisymmetric"), dict_.scopedKey("axisymmetric"), {}, fn);
    });
    std::cout << "meshProjection " << name_ << ": " << slotPhase_.size() << " phase(s) onto the " << mesh_->nCells()
              << " cells of " << meshCase_.string() << (axisymmetric_ ? " (axisymmetric: x = r, y = z)" : "")
              << ", " << (method_ == projectionMethod::kernel ? "kernel" : "deposit");
    if (means_)
        std::cout << "; means over [" << timeStart_ << ", " << timeEnd_ << "] from this run's samples on (time "
                  << s.time << ")";
    std::cout << "\n";
    mean_ = meanSums();
    // runTime writes at multiples of the interval from the start
    nextWrite_ = s.time + (writeControl_ == "runTime" ? writeInterval_ : 0);
    lastStepWritten_ = s.timeIndex;
    sample(s);
}

void meshProjection::write(const runState& s) { sample(s); }

bool meshProjection::inMeanWindow(scalar t) const
{
    return means_ && t >= timeStart_ - 1e-12*std::max(1.0, std::abs(timeStart_))
                  && t <= timeEnd_ + 1e-12*std::max(1.0, std::abs(timeEnd_));
}

void meshProjection::meanFields(std::size_t k, std::vector<scalar>& alpha, std::vector<scalar>& alphaW,
                                std::vector<Vec3>& U, std::vector<Vec3>& UW) const
{
    const std::size_t nC = std::size_t(pm_->nCells());
    const auto& measure = pm_->measure();
    const auto& L = pm_->cellLength();
    const meanSums& m = mean_;
    const scalar K = scalar(m.K);
    // the first sample alone: its weighted sums with dt = 1 (a constant dt cancels)
    const projectionSums* p = m.pending ? &m.first : nullptr;
    if (alpha_)
    {
        const std::vector<scalar>& wV = p ? p->wV : m.wV;
        const std::vector<scalar>& wN = p ? p->wn : m.wN;
        scalar count = 0, weight = 0;
        for (std::size_t c = 0; c < nC; ++c)
        {
            count += m.N[k*nC + c];
            weight += wN[k*nC + c]/L[c];
        }
        const scalar C = omegaScale(count, weight);
        alpha.assign(nC, 0);
        alphaW.assign(nC, 0);
        for (std::size_t c = 0; c < nC; ++c)
        {
            const std::size_t i = k*nC + c;
            alpha[c] = volumeFraction(m.V[i], measure[c], method_)/K;
            alphaW[c] = C > 0 ? volumeFraction(C*wV[i]/L[c], measure[c], method_)/K : alpha[c];
        }
    }
    if (U_)
    {
        const std::vector<scalar>& wM = p ? p->wM : m.wM;
        const std::vector<Vec3>& wMU = p ? p->wMU : m.wMU;
        U.assign(nC, Vec3());
        UW.assign(nC, Vec3());
        for (std::size_t c = 0; c < nC; ++c)
        {
            const std::size_t i = k*nC + c;
            U[c] = massMean(m.MU[i], m.M[i]);
            UW[c] = wM[i] > 0 ? massMean(wMU[i], wM[i]) : U[c];
        }
    }
}

void meshProjection::sample(const runState& s)
{
    const bool inWindow = inMeanWindow(s.time);
    const projectionSums sums = projectParticles(*pm_, s.model, s.P, phaseSlot_, int(slotPhase_.size()), method_,
                                                 projectionRequest{alpha_, U_, inWindow});
    if (inWindow) mean_.add(sums, s.time);
    const bool writeMeans = means_ && mean_.K > 0;
    const std::string time = timeNameOf(s.caseDir, s.time);

    // every field of this time, then the checks of all targets, then the writes
    struct scalarOut { std::string name; std::vector<scalar> v; };
    struct vectorOut { std::string name; std::vector<Vec3> v; };
    std::vector<scalarOut> scalars;
    std::vector<vectorOut> vectors;
    const std::size_t nC = std::size_t(pm_->nCells());
    const auto& measure = pm_->measure();
    for (std::size_t k = 0; k < slotPhase_.size(); ++k)
    {
        const std::string tail = "." + slotPhase_[k] + suffix_;
        if (alpha_)
        {
            std::vector<scalar> a(nC);
            for (std::size_t c = 0; c < nC; ++c) a[c] = volumeFraction(sums.V[k*nC + c], measure[c], method_);
            scalars.push_back({"alpha" + tail, std::move(a)});
        }
        if (U_)
        {
            std::vector<Vec3> u(nC);
            for (std::size_t c = 0; c < nC; ++c) u[c] = massMean(sums.MU[k*nC + c], sums.M[k*nC + c]);
            vectors.push_back({"U" + tail, std::move(u)});
        }
        if (writeMeans)
        {
            std::vector<scalar> a, aW;
            std::vector<Vec3> u, uW;
            meanFields(k, a, aW, u, uW);
            if (alpha_)
            {
                scalars.push_back({"alpha" + tail + "Mean", std::move(a)});
                scalars.push_back({"alpha" + tail + "MeanW", std::move(aW)});
            }
            if (U_)
            {
                vectors.push_back({"U" + tail + "Mean", std::move(u)});
                vectors.push_back({"U" + tail + "MeanW", std::move(uW)});
            }
        }
    }
    Pstream::everyRank([&]()
    {
        auto check = [&](const std::string& field, const std::string& className)
        {
            const fs::path file = meshCase_ / time / field;
            std::error_code ec;
            if (!fs::exists(file, ec) || foam::fileClass(file) == className) return;
            const word key = dict_.found("fieldSuffix") ? "fieldSuffix" : "type";
            fatalIOError(msg() << "Cannot write the " << className << " " << file.string() << ": a file of class "
                         << foam::fileClass(file) << " is there already (another field of that name). Set "
                         "fieldSuffix (e.g. SPH) so that the projected fields have names of their own, or remove "
                         "the file", dict_.location(key), dict_.scopedKey(key), {}, fn);
        };
        for (const auto& f : scalars) check(f.name, "volScalarField");
        for (const auto& f : vectors) check(f.name, "volVectorField");
        for (const foam::polyPatch& p : mesh_->boundary()) foam::patchFieldEntry(*mesh_, p, "0");
    });
    if (Pstream::master())
    {
        for (const auto& f : scalars) foam::writeVolField(meshCase_, time, f.name, *mesh_, f.v, foam::dimless);
        for (const auto& f : vectors) foam::writeVolField(meshCase_, time, f.name, *mesh_, f.v, foam::dimVelocity);
    }
    Pstream::barrier();
    std::cout << "meshProjection " << name_ << ": time " << time << ", " << sums.nProjected << " particles";
    if (sums.nOutside) std::cout << " (" << sums.nOutside << " outside the mesh, not projected)";
    std::cout << " -> " << (meshCase_ / time).string();
    if (writeMeans) std::cout << " (means of " << mean_.K << " samples)";
    std::cout << "\n";
}

} // namespace sph
