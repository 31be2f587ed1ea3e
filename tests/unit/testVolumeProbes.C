// volumeProbes::slabVolume: the volume of a slab |(x - point).n| < t/2 clipped to
// a box, against closed forms: an axis-aligned slab, the diagonal slab of a unit
// cube (cross-section sqrt(2) - 2|s| at offset s), a slab containing the box, and
// one that misses it.
#include "volumeProbes.H"

#include <gtest/gtest.h>

#include <cmath>

using namespace sph;

TEST(volumeProbes, slabVolumeClosedForms)
{
    const Vec3 lo(0, 0, 0), hi(1, 1, 1), centre(0.5, 0.5, 0.5);
    const scalar t = 0.2, r2 = std::sqrt(2.0);
    EXPECT_NEAR(volumeProbes::slabVolume(lo, hi, centre, Vec3(0, 0, 1), t, 3), t, 1e-14);
    // the diagonal plane x + y = 1: integral of (sqrt 2 - 2|s|) over |s| < t/2
    const Vec3 diag(1/r2, 1/r2, 0), minus(-1/r2, 1/r2, 0);
    EXPECT_NEAR(volumeProbes::slabVolume(lo, hi, centre, diag, t, 3), r2*t - t*t/2, 1e-14);
    // the other diagonal (a negative component: the mirrored axis)
    EXPECT_NEAR(volumeProbes::slabVolume(lo, hi, centre, minus, t, 3), r2*t - t*t/2, 1e-14);
    // 2D: the same areas, z ignored
    EXPECT_NEAR(volumeProbes::slabVolume(lo, Vec3(1, 1, 0), Vec3(0.5, 0.5, 7), diag, t, 2), r2*t - t*t/2, 1e-14);
    // a slab wider than the box: the box; one beside it: nothing
    EXPECT_NEAR(volumeProbes::slabVolume(lo, hi, centre, Vec3(0.6, 0, 0.8), 10, 3), 1, 1e-14);
    EXPECT_EQ(volumeProbes::slabVolume(lo, hi, Vec3(3, 0, 0), Vec3(1, 0, 0), t, 3), 0);
    const scalar s = 0.1, r3 = std::sqrt(3.0);
    const Vec3 n(1/r3, 1/r3, 1/r3);
    // a slab centred on the corner, half-width s sqrt 3: inside the box x + y + z < 3 s, the
    // tetrahedron of legs 3 s
    EXPECT_NEAR(volumeProbes::slabVolume(lo, hi, Vec3(0, 0, 0), n, 2*s*r3, 3), std::pow(3*s, 3)/6, 1e-14);
}
