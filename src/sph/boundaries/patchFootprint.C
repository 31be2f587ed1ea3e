#include "patchFootprint.H"
#include "error.H"

#include <cmath>

namespace sph
{

namespace
{
Vec3 unitIn(const dictionary& d, const word& key, int dim)
{
    Vec3 v = d.get<Vec3>(key);
    if (dim == 2) v.z = 0;
    const scalar m = mag(v);
    if (!(m > 0))
        fatalIOError(key + " must be a non-zero vector" + (dim == 2 ? " in the xy-plane (2D case)" : ""),
                     d.location(key), d.scopedKey(key));
    return v/m;
}

scalar positive(const dictionary& d, const word& key)
{
    const scalar v = d.get<scalar>(key);
    if (!(v > 0)) fatalIOError(msg() << key << " must be positive, not " << v, d.location(key), d.scopedKey(key));
    return v;
}
} // namespace

patchFootprint patchFootprint::read(const dictionary& d, int dim)
{
    patchFootprint f;
    f.dim = dim;
    const word type = d.getWord("type", {"rectangle", "disc", "annulus"});
    f.centre = d.get<Vec3>("centre");
    if (dim == 2) f.centre.z = 0;
    f.normal = unitIn(d, "normal", dim);
    auto inPlane = [&](Vec3 e)
    {
        // Gram-Schmidt against the normal
        e = e - dot(e, f.normal)*f.normal;
        const scalar m = mag(e);
        return m > 1e-12 ? e/m : Vec3();
    };
    if (dim == 2) f.e1 = Vec3(-f.normal.y, f.normal.x, 0);
    if (type == "rectangle")
    {
        d.checkKeys({"type", "centre", "normal", "e1", "halfExtents"});
        f.type = shape::rectangle;
        if (dim == 3)
        {
            f.e1 = inPlane(unitIn(d, "e1", dim));
            if (mag(f.e1) == 0)
                fatalIOError("e1 must not be parallel to the normal", d.location("e1"), d.scopedKey("e1"));
        }
        else if (d.found("e1"))
        {
            const Vec3 e = inPlane(unitIn(d, "e1", dim));
            if (mag(e) == 0) fatalIOError("e1 must not be parallel to the normal", d.location("e1"), d.scopedKey("e1"));
            f.e1 = e;
        }
        const Vec3 he = d.get<Vec3>("halfExtents");
        f.halfA = he.x;
        f.halfB = dim == 3 ? he.y : 0;
        if (!(f.halfA > 0) || (dim == 3 && !(f.halfB > 0)))
            fatalIOError(msg() << "halfExtents (a b) must be positive" << (dim == 2 ? " (a; b is unused in 2D)" : ""),
                         d.location("halfExtents"), d.scopedKey("halfExtents"));
    }
    else
    {
        f.type = type == "disc" ? shape::disc : shape::annulus;
        if (type == "disc")
        {
            d.checkKeys({"type", "centre", "normal", "radius"});
            f.radius = positive(d, "radius");
        }
        else
        {
            d.checkKeys({"type", "centre", "normal", "innerRadius", "outerRadius"});
            f.innerRadius = positive(d, "innerRadius");
            f.outerRadius = positive(d, "outerRadius");
            if (!(f.outerRadius > f.innerRadius))
                fatalIOError(msg() << "outerRadius " << f.outerRadius << " must exceed innerRadius " << f.innerRadius,
                             d.location("outerRadius"), d.scopedKey("outerRadius"));
        }
        if (dim == 3)
        {
            // any in-plane basis: e1 from the axis least aligned with the normal
            const Vec3 n = f.normal;
            const Vec3 trial = std::abs(n.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
            f.e1 = inPlane(trial);
        }
    }
    if (dim == 3)
    {
        const Vec3 n = f.normal, a = f.e1;
        f.e2 = Vec3(n.y*a.z - n.z*a.y, n.z*a.x - n.x*a.z, n.x*a.y - n.y*a.x);
    }
    return f;
}

bool patchFootprint::inside(const Vec3& x, scalar tol) const
{
    switch (type)
    {
        case shape::rectangle:
            return std::abs(eta(x)) <= halfA + tol && (dim == 2 || std::abs(zeta(x)) <= halfB + tol);
        case shape::disc:
            return r(x) <= radius + tol;
        case shape::annulus:
        {
            const scalar rr = r(x);
            return rr >= innerRadius - tol && rr <= outerRadius + tol;
        }
    }
    return false;
}

scalar patchFootprint::area() const
{
    const scalar pi = 3.14159265358979323846;
    switch (type)
    {
        case shape::rectangle: return dim == 2 ? 2*halfA : 4*halfA*halfB;
        case shape::disc: return dim == 2 ? 2*radius : pi*radius*radius;
        case shape::annulus:
            return dim == 2 ? 2*(outerRadius - innerRadius)
                            : pi*(outerRadius*outerRadius - innerRadius*innerRadius);
    }
    return 0;
}

std::string patchFootprint::shapeName() const
{
    switch (type)
    {
        case shape::rectangle: return "rectangle";
        case shape::disc: return "disc";
        case shape::annulus: return "annulus";
    }
    return "";
}

} // namespace sph
