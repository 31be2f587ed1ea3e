/*---------------------------------------------------------------------------*\
  sph4foam: the plane and footprint of an open boundary (inlet or outlet).

Description
    A patch has a centre c, a unit normal n along the flow (an inlet's points
    into the domain, an outlet's out of it) and a footprint on the plane
    through c normal to n. Coordinates of a point x:
        s    = (x - c).n               signed distance from the marker plane
        eta  = (x - c).e1, zeta = (x - c).e2   in-plane (e2 = n x e1; 2D: none)
        r    = |x - c - s n|           distance from the patch axis
    Footprints:
        rectangle   |eta| <= a (and |zeta| <= b in 3D)
        disc        r <= R
        annulus     Ri <= r <= Ro
    In 2D the plane is a line: a rectangle and a disc are the segment
    |eta| <= a (R), an annulus the two slots Ri <= |eta| <= Ro.

    The profile coordinate: a rectangle is a channel across eta (half-width a;
    in 3D the profile does not depend on zeta, the span), a disc a pipe (2D: a
    channel of half-width R), an annulus an annular duct (2D: a channel in each
    slot).

Usage (the 'geometry' of an open boundary)
    geometry { type rectangle; centre (0 0 0); normal (1 0 0); e1 (0 1 0); halfExtents (1e-3 1e-3 0); }   // (a b 0); 2D: (a 0 0)
    geometry { type disc;      centre (0 0 0); normal (0 0 1); radius 1e-3; }
    geometry { type annulus;   centre (0 0 0); normal (0 0 1); innerRadius 1e-3; outerRadius 2e-3; }
\*---------------------------------------------------------------------------*/
#pragma once

#include "dictionary.H"
#include "primitives.H"

#include <string>

namespace sph
{

struct patchFootprint
{
    enum class shape { rectangle, disc, annulus };
    shape type = shape::rectangle;
    int dim = 2;
    Vec3 centre, normal, e1, e2;
    scalar halfA = 0, halfB = 0;            // rectangle
    scalar radius = 0;                      // disc
    scalar innerRadius = 0, outerRadius = 0; // annulus

    scalar s(const Vec3& x) const { return dot(x - centre, normal); }
    scalar eta(const Vec3& x) const { return dot(x - centre, e1); }
    scalar zeta(const Vec3& x) const { return dim == 3 ? dot(x - centre, e2) : 0; }
    scalar r(const Vec3& x) const
    {
        const Vec3 d = x - centre;
        const Vec3 t = d - dot(d, normal)*normal;
        return mag(t);
    }

    //- Whether the projection of x onto the plane lies in the footprint
    //  (tolerance tol, a length, added outward)
    bool inside(const Vec3& x, scalar tol = 0) const;

    //- Footprint area (2D: length)
    scalar area() const;

    //- Name of the shape, for messages
    std::string shapeName() const;

    //- Read from a 'geometry' dictionary; dim 2 or 3
    static patchFootprint read(const dictionary& d, int dim);
};

} // namespace sph
