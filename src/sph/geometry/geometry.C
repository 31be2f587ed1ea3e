#include "geometry.H"
#include "runTimeSelection.H"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sph
{

namespace
{

constexpr scalar big = 1e300;

//- Coordinates that count: in 2D the z component is dropped
Vec3 flat(const Vec3& p, int dim) { return dim == 2 ? Vec3(p.x, p.y, 0) : p; }

//- The types of 'type', each added beside its class
using geometryTable = runTimeSelection<geometry, const dictionary&, int>;

//- A 3D primitive named in a 2D case: fatal, after the primitive's own checks
void require3D(const dictionary& d, int dim, const std::string& alternatives = "")
{
    if (dim == 2)
        fatalIOError("'" + d.get<word>("type") + "' is a 3D primitive; in 2D use box or sphere (a circle)"
                     + alternatives, d.location("type"), d.scopedKey("type"));
}

class boxGeom : public geometry
{
    Vec3 lo_, hi_;
    int dim_;
public:
    boxGeom(const dictionary& d, int dim)
        : lo_(d.get<Vec3>("min")), hi_(d.get<Vec3>("max")), dim_(dim)
    {
        d.checkKeys({"type", "min", "max", "invert"});
        for (int i = 0; i < dim; ++i)
            if (!(hi_[i] > lo_[i]))
                fatalIOError("box max must exceed min in every direction", d.location("max"),
                             d.scopedKey("max"));
    }
    scalar distance(const Vec3& p0) const override
    {
        const Vec3 p = flat(p0, dim_);
        scalar outside2 = 0, inside = -big;
        for (int i = 0; i < dim_; ++i)
        {
            const scalar c = 0.5*(lo_[i] + hi_[i]), e = 0.5*(hi_[i] - lo_[i]);
            const scalar q = std::abs(p[i] - c) - e;
            if (q > 0) outside2 += q*q;
            inside = std::max(inside, q);
        }
        return outside2 > 0 ? std::sqrt(outside2) : inside;
    }
    void bounds(Vec3& lo, Vec3& hi) const override { lo = lo_; hi = hi_; if (dim_ == 2) { lo.z = hi.z = 0; } }
};
const geometryTable::add<boxGeom> addBox("box");

class sphereGeom : public geometry
{
    Vec3 c_; scalar r_; int dim_;
public:
    sphereGeom(const dictionary& d, int dim)
        : c_(d.get<Vec3>("centre")), r_(d.get<scalar>("radius")), dim_(dim)
    {
        d.checkKeys({"type", "centre", "radius", "invert"});
        if (!(r_ > 0)) fatalIOError("radius must be positive", d.location("radius"), d.scopedKey("radius"));
    }
    scalar distance(const Vec3& p) const override { return mag(flat(p - c_, dim_)) - r_; }
    void bounds(Vec3& lo, Vec3& hi) const override
    {
        lo = c_ - Vec3(r_, r_, r_); hi = c_ + Vec3(r_, r_, r_);
        if (dim_ == 2) { lo.z = hi.z = 0; }
    }
};
const geometryTable::add<sphereGeom> addSphere("sphere");

//- Finite cylinder or annulus between point1 and point2 (3D); radial distances
class annulusGeom : public geometry
{
    Vec3 a_, axis_; scalar len_, ri_, ro_;
public:
    annulusGeom(const dictionary& d, bool annulus, int dim)
    {
        if (annulus) d.checkKeys({"type", "point1", "point2", "innerRadius", "outerRadius", "invert"});
        else d.checkKeys({"type", "point1", "point2", "radius", "invert"});
        a_ = d.get<Vec3>("point1");
        const Vec3 b = d.get<Vec3>("point2");
        len_ = mag(b - a_);
        if (!(len_ > 0)) fatalIOError("point1 and point2 coincide", d.location("point2"), d.scopedKey("point2"));
        axis_ = (b - a_)/len_;
        ri_ = annulus ? d.get<scalar>("innerRadius") : 0;
        ro_ = annulus ? d.get<scalar>("outerRadius") : d.get<scalar>("radius");
        if (!(ro_ > ri_) || ri_ < 0)
            fatalIOError("radii must satisfy 0 <= innerRadius < outerRadius",
                         d.location(annulus ? "outerRadius" : "radius"), d.scope());
        require3D(d, dim);
    }
    scalar distance(const Vec3& p) const override
    {
        const Vec3 rel = p - a_;
        const scalar s = dot(rel, axis_);
        const scalar r = mag(rel - s*axis_);
        const scalar dr = ri_ > 0 ? std::max(r - ro_, ri_ - r) : r - ro_;
        const scalar dz = std::max(-s, s - len_);
        if (dr > 0 && dz > 0) return std::sqrt(dr*dr + dz*dz);
        return std::max(dr, dz);
    }
    void bounds(Vec3& lo, Vec3& hi) const override
    {
        const Vec3 b = a_ + len_*axis_;
        for (int i = 0; i < 3; ++i)
        {
            lo[i] = std::min(a_[i], b[i]) - ro_;
            hi[i] = std::max(a_[i], b[i]) + ro_;
        }
    }
};
const geometryTable::add<> addCylinder("cylinder", [](const dictionary& d, int dim) -> std::unique_ptr<geometry>
{ return std::make_unique<annulusGeom>(d, false, dim); });
const geometryTable::add<> addAnnulus("annulus", [](const dictionary& d, int dim) -> std::unique_ptr<geometry>
{ return std::make_unique<annulusGeom>(d, true, dim); });

class halfSpaceGeom : public geometry
{
    Vec3 p_, n_; int dim_;
public:
    halfSpaceGeom(const dictionary& d, int dim) : dim_(dim)
    {
        d.checkKeys({"type", "point", "normal", "invert"});
        p_ = d.get<Vec3>("point");
        n_ = flat(d.get<Vec3>("normal"), dim);
        const scalar m = mag(n_);
        if (!(m > 0)) fatalIOError("normal must be non-zero", d.location("normal"), d.scopedKey("normal"));
        n_ = n_/m;
    }
    scalar distance(const Vec3& p) const override { return dot(flat(p - p_, dim_), n_); }
    void bounds(Vec3& lo, Vec3& hi) const override { lo = Vec3(-big, -big, -big); hi = Vec3(big, big, big); }
};
const geometryTable::add<halfSpaceGeom> addHalfSpace("halfSpace");

constexpr scalar pi = 3.14159265358979323846;

//- A relative amplitude eps with |eps| < 1 (the perturbed radius stays positive)
scalar relativeAmplitude(const dictionary& d)
{
    const scalar eps = d.get<scalar>("amplitude");
    if (!(std::abs(eps) < 1))
        fatalIOError(msg() << "amplitude " << eps << " must satisfy |amplitude| < 1 (it is relative"
                     " to the radius: the perturbed radius must stay positive)",
                     d.location("amplitude"), d.scopedKey("amplitude"));
    return eps;
}

scalar positive(const dictionary& d, const word& key)
{
    const scalar v = d.get<scalar>(key);
    if (!(v > 0)) fatalIOError(msg() << key << " must be positive, found " << v, d.location(key), d.scopedKey(key));
    return v;
}

//- Legendre polynomial P_n(x) and its derivative dP_n/dx (three-term recurrences)
void legendre(int n, scalar x, scalar& P, scalar& dP)
{
    scalar p0 = 1, p1 = x, d0 = 0, d1 = 1;
    if (n == 0) { P = 1; dP = 0; return; }
    for (int k = 1; k < n; ++k)
    {
        const scalar p2 = ((2*k + 1)*x*p1 - k*p0)/(k + 1);
        const scalar d2 = d0 + (2*k + 1)*p1;   // P'_{k+1} = P'_{k-1} + (2k + 1) P_k
        p0 = p1; p1 = p2; d0 = d1; d1 = d2;
    }
    P = p1; dP = d1;
}

//- r < R (1 + eps cos(n theta)) in 2D, r < R (1 + eps P_n(cos theta)) in 3D.
//  Distance: (r - rs) cos(alpha), rs the surface radius on the ray through p and
//  alpha the angle between the ray and the surface normal there, i.e. the
//  distance to the tangent plane at that surface point (= F/|grad F| at rs).
class perturbedSphereGeom : public geometry
{
    Vec3 c_, axis_; scalar R_, eps_; int n_, dim_;
    scalar rsMin_ = 0;

    //- Surface radius rs and its angular derivative (1/rs) d rs/d theta along the polar angle
    void surface(const Vec3& rel, scalar r, scalar& rs, scalar& slope) const
    {
        if (dim_ == 2)
        {
            const scalar theta = std::atan2(rel.y, rel.x);
            rs = R_*(1 + eps_*std::cos(n_*theta));
            slope = -R_*eps_*n_*std::sin(n_*theta)/rs;
        }
        else
        {
            const scalar mu = std::clamp(dot(rel, axis_)/r, scalar(-1), scalar(1));
            const scalar sinTheta = std::sqrt(std::max(scalar(0), 1 - mu*mu));
            scalar P, dP;
            legendre(n_, mu, P, dP);
            rs = R_*(1 + eps_*P);
            slope = -R_*eps_*dP*sinTheta/rs;   // d/dtheta P_n(cos theta) = -sin(theta) P_n'
        }
    }
public:
    perturbedSphereGeom(const dictionary& d, int dim) : dim_(dim)
    {
        d.checkKeys({"type", "centre", "radius", "mode", "amplitude", "axis", "invert"});
        c_ = flat(d.get<Vec3>("centre"), dim);
        R_ = positive(d, "radius");
        n_ = d.get<int>("mode");
        if (n_ < 0) fatalIOError(msg() << "mode must be an integer >= 0, found " << n_, d.location("mode"), d.scopedKey("mode"));
        eps_ = relativeAmplitude(d);
        axis_ = d.getOrDefault<Vec3>("axis", Vec3(0, 0, 1));
        if (dim == 3)
        {
            const scalar m = mag(axis_);
            if (!(m > 0)) fatalIOError("axis must be non-zero", d.location("axis"), d.scopedKey("axis"));
            axis_ = axis_/m;
        }
        // smallest surface radius (the distance from the centre to the surface)
        rsMin_ = R_*(1 + std::abs(eps_));
        for (int i = 0; i <= 4096; ++i)
        {
            const scalar theta = (dim == 2 ? 2*pi : pi)*i/4096;
            scalar P = std::cos(n_*theta), dP = 0;
            if (dim == 3) legendre(n_, std::cos(theta), P, dP);
            rsMin_ = std::min(rsMin_, R_*(1 + eps_*P));
        }
    }
    scalar distance(const Vec3& p) const override
    {
        const Vec3 rel = flat(p, dim_) - c_;
        const scalar r = mag(rel);
        if (!(r > 1e-12*R_)) return -rsMin_;
        scalar rs, slope;
        surface(rel, r, rs, slope);
        return (r - rs)/std::sqrt(1 + slope*slope);
    }
    void bounds(Vec3& lo, Vec3& hi) const override
    {
        const scalar e = R_*(1 + std::abs(eps_));
        lo = c_ - Vec3(e, e, e); hi = c_ + Vec3(e, e, e);
        if (dim_ == 2) { lo.z = hi.z = 0; }
    }
};
const geometryTable::add<perturbedSphereGeom> addPerturbedSphere("perturbedSphere");

//- s < a cos(k t + phase): below a cosine surface. Distance F/|grad F|, F = s - a cos(k t + phase)
class waveSurfaceGeom : public geometry
{
    Vec3 p_, n_, t_; scalar k_, a_, phase_; int dim_;
public:
    waveSurfaceGeom(const dictionary& d, int dim) : dim_(dim)
    {
        d.checkKeys({"type", "point", "normal", "direction", "wavelength", "amplitude", "phase", "invert"});
        p_ = flat(d.get<Vec3>("point"), dim);
        n_ = flat(d.get<Vec3>("normal"), dim);
        const scalar m = mag(n_);
        if (!(m > 0)) fatalIOError("normal must be non-zero", d.location("normal"), d.scopedKey("normal"));
        n_ = n_/m;
        const Vec3 t0 = flat(d.get<Vec3>("direction"), dim);
        t_ = t0 - dot(t0, n_)*n_;
        const scalar mt = mag(t_);
        if (!(mt > 1e-6*mag(t0)) || !(mag(t0) > 0))
            fatalIOError(dim == 2 && mag(t0) == 0
                         ? "direction has no component in the xy-plane (2D)"
                         : "direction must not be parallel to normal (or zero)",
                         d.location("direction"), d.scopedKey("direction"));
        t_ = t_/mt;
        k_ = 2*pi/positive(d, "wavelength");
        a_ = d.get<scalar>("amplitude");
        phase_ = d.getOrDefault<scalar>("phase", 0);
    }
    scalar distance(const Vec3& p) const override
    {
        const Vec3 rel = flat(p, dim_) - p_;
        const scalar arg = k_*dot(rel, t_) + phase_;
        const scalar slope = a_*k_*std::sin(arg);
        return (dot(rel, n_) - a_*std::cos(arg))/std::sqrt(1 + slope*slope);
    }
    void bounds(Vec3& lo, Vec3& hi) const override { lo = Vec3(-big, -big, -big); hi = Vec3(big, big, big); }
};
const geometryTable::add<waveSurfaceGeom> addWaveSurface("waveSurface");

//- Finite cylinder (3D) of radius R (1 + eps cos(k s + phase)), 0 <= s <= len. Radial
//  part F/|grad F|, F = rho - R (1 + eps cos(k s + phase)); ends as for the cylinder.
class perturbedCylinderGeom : public geometry
{
    Vec3 a_, axis_; scalar len_, R_, k_, eps_, phase_;
public:
    perturbedCylinderGeom(const dictionary& d, int dim)
    {
        d.checkKeys({"type", "point1", "point2", "radius", "wavelength", "amplitude", "phase", "invert"});
        a_ = d.get<Vec3>("point1");
        const Vec3 b = d.get<Vec3>("point2");
        len_ = mag(b - a_);
        if (!(len_ > 0)) fatalIOError("point1 and point2 coincide", d.location("point2"), d.scopedKey("point2"));
        axis_ = (b - a_)/len_;
        R_ = positive(d, "radius");
        k_ = 2*pi/positive(d, "wavelength");
        eps_ = relativeAmplitude(d);
        phase_ = d.getOrDefault<scalar>("phase", 0);
        require3D(d, dim, ", or perturbedSphere/waveSurface");
    }
    scalar distance(const Vec3& p) const override
    {
        const Vec3 rel = p - a_;
        const scalar s = dot(rel, axis_);
        const scalar rho = mag(rel - s*axis_);
        const scalar arg = k_*std::clamp(s, scalar(0), len_) + phase_;
        const scalar slope = R_*eps_*k_*std::sin(arg);
        const scalar dr = (rho - R_*(1 + eps_*std::cos(arg)))/std::sqrt(1 + slope*slope);
        const scalar dz = std::max(-s, s - len_);
        if (dr > 0 && dz > 0) return std::sqrt(dr*dr + dz*dz);
        return std::max(dr, dz);
    }
    void bounds(Vec3& lo, Vec3& hi) const override
    {
        const Vec3 b = a_ + len_*axis_;
        const scalar ro = R_*(1 + std::abs(eps_));
        for (int i = 0; i < 3; ++i)
        {
            lo[i] = std::min(a_[i], b[i]) - ro;
            hi[i] = std::max(a_[i], b[i]) + ro;
        }
    }
};
const geometryTable::add<perturbedCylinderGeom> addPerturbedCylinder("perturbedCylinder");

class combinationGeom : public geometry
{
public:
    enum class op { unite, intersect, subtract };
private:
    op op_;
    std::unique_ptr<geometry> base_;
    std::vector<std::unique_ptr<geometry>> parts_;

    static std::vector<std::unique_ptr<geometry>> readParts(const dictionary& d, const word& key, int dim)
    {
        std::vector<std::unique_ptr<geometry>> parts;
        const dictionary& sub = d.subDict(key);
        for (const word& k : sub.toc())
        {
            if (!sub.isDict(k))
                fatalIOError("expected a geometry sub-dictionary, found entry '" + k + "'",
                             sub.location(k), sub.scopedKey(k));
            parts.push_back(geometry::New(sub.subDict(k), dim));
        }
        if (parts.empty())
            fatalIOError("'" + key + "' lists no geometry", sub.location(), sub.scope());
        return parts;
    }
public:
    combinationGeom(const dictionary& d, op o, int dim) : op_(o)
    {
        if (o == op::subtract)
        {
            d.checkKeys({"type", "base", "subtract", "invert"});
            base_ = geometry::New(d.subDict("base"), dim);
            parts_ = readParts(d, "subtract", dim);
        }
        else
        {
            d.checkKeys({"type", "parts", "invert"});
            parts_ = readParts(d, "parts", dim);
        }
    }
    scalar distance(const Vec3& p) const override
    {
        if (op_ == op::subtract)
        {
            scalar s = base_->distance(p);
            for (const auto& g : parts_) s = std::max(s, -g->distance(p));
            return s;
        }
        scalar s = op_ == op::unite ? big : -big;
        for (const auto& g : parts_)
            s = op_ == op::unite ? std::min(s, g->distance(p)) : std::max(s, g->distance(p));
        return s;
    }
    void bounds(Vec3& lo, Vec3& hi) const override
    {
        if (op_ == op::subtract) { base_->bounds(lo, hi); return; }
        lo = Vec3(big, big, big); hi = Vec3(-big, -big, -big);
        if (op_ == op::intersect) { lo = -lo; hi = -hi; }
        for (const auto& g : parts_)
        {
            Vec3 l, h;
            g->bounds(l, h);
            for (int i = 0; i < 3; ++i)
            {
                if (op_ == op::unite) { lo[i] = std::min(lo[i], l[i]); hi[i] = std::max(hi[i], h[i]); }
                else { lo[i] = std::max(lo[i], l[i]); hi[i] = std::min(hi[i], h[i]); }
            }
        }
    }
};
const geometryTable::add<> addUnion("union", [](const dictionary& d, int dim) -> std::unique_ptr<geometry>
{ return std::make_unique<combinationGeom>(d, combinationGeom::op::unite, dim); });
const geometryTable::add<> addIntersection("intersection", [](const dictionary& d, int dim) -> std::unique_ptr<geometry>
{ return std::make_unique<combinationGeom>(d, combinationGeom::op::intersect, dim); });
const geometryTable::add<> addDifference("difference", [](const dictionary& d, int dim) -> std::unique_ptr<geometry>
{ return std::make_unique<combinationGeom>(d, combinationGeom::op::subtract, dim); });

class invertedGeom : public geometry
{
    std::unique_ptr<geometry> g_;
public:
    explicit invertedGeom(std::unique_ptr<geometry> g) : g_(std::move(g)) {}
    scalar distance(const Vec3& p) const override { return -g_->distance(p); }
    void bounds(Vec3& lo, Vec3& hi) const override { lo = Vec3(-big, -big, -big); hi = Vec3(big, big, big); }
};

} // namespace

const std::vector<std::string>& geometry::typeNames()
{
    static const std::vector<std::string> names = geometryTable::table().names();
    return names;
}

std::unique_ptr<geometry> geometry::inverted(std::unique_ptr<geometry> g)
{
    return std::make_unique<invertedGeom>(std::move(g));
}

std::unique_ptr<geometry> geometry::New(const dictionary& d, int dim)
{
    auto g = geometryTable::New(d, "type", d, dim);
    if (d.getOrDefault<bool>("invert", false)) g = std::make_unique<invertedGeom>(std::move(g));
    return g;
}

} // namespace sph
