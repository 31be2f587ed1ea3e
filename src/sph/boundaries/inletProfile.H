/*---------------------------------------------------------------------------*\
  sph4foam: the velocity profile of an inlet (docs/design/openBoundaries.md, 2).

Description
    u(x, t) = f(t) [U(xi) n + u'(x, t)] on an inlet of footprint F (patchFootprint),
    f the ramp (a function1, evaluated by the caller), U the mean profile along
    the normal n, scaled so that its area mean over F is the requested mean Ub
    (for every type and footprint; closed form where there is one, quadrature
    otherwise), u' optional synthetic turbulence.

    Profile coordinate xi (from patchFootprint): q = |eta| for a rectangle (a
    channel across eta, half-width a; in 3D independent of zeta, the span) and
    for every 2D footprint; q = r for a 3D disc (pipe) or annulus. Walls: q = a
    (rectangle), R (disc), Ri and Ro (annulus; 2D: the two slots Ri <= |eta| <= Ro,
    each a channel). Outside F, q is clamped to F: the wall value (0 for laminar
    and turbulent).

    uniform     U = Ub
    laminar     channel (half-width b, eta from the midline of the channel or slot):
                    U = 1.5 Ub (1 - eta^2/b^2)
                pipe:  U = 2 Ub (1 - r^2/R^2)
                annulus (exact), L = ln(Ro/Ri):
                    U = 2 Ub [Ro^2 - r^2 - (Ro^2 - Ri^2) ln(Ro/r)/L] / [Ro^2 + Ri^2 - (Ro^2 - Ri^2)/L],
                    maximum at r_m^2 = (Ro^2 - Ri^2)/(2 L)
    turbulent   y the distance to the nearer wall, delta the distance from that
                wall to the split: the centreline (channel, pipe; the slot middle
                in 2D) or, for a 3D annulus, r_m of the laminar profile (an
                approximation: the split of the turbulent annulus lies nearer the
                inner wall).
                law powerLaw: U = Uc (y/delta)^(1/n); Ub/Uc = 2n^2/((n+1)(2n+1)) for
                    the pipe, n/(n+1) for a channel, in closed form for the annulus
                law logLaw (Reichardt), kappa = 0.41, y+ = y u_tau/nu (nu of the phase):
                    U = u_tau [ln(1 + kappa y+)/kappa + 7.8 (1 - exp(-y+/11) - (y+/11) exp(-y+/3))]
                    u_tau by bisection so that the area mean is Ub (quadrature,
                    dyadic panels towards each wall). On a 3D annulus the two
                    sides share u_tau and differ in delta, so U jumps at r_m by
                    about (u_tau/kappa) ln(delta_o/delta_i).
    table       U = s T(c), T the linear interpolation of a two-column file (c U),
                clamped at its ends; c = r (3D disc/annulus; 2D: |eta|) or eta
                (signed; 3D rectangle, any 2D footprint); s = Ub/<T> with
                normalise yes (exact area mean of the piecewise-linear T), 1 with
                normalise no (then mean() is <T>).

    Fluctuations (random Fourier modes, Kraichnan/Smirnov style):
        u'(x, t) = sqrt(2) I Ub sum_i q_i sigma_i cos(k_i.(x - c - Ub t n) + psi_i + omega_i t)
    N modes, |k_i| log-uniform in N equal bins of ln k over [k_p/8, 8 k_p],
    k_p = 1.55 k_e the peak of the von Karman spectrum
    E(k) ~ (k/k_e)^4/(1 + (k/k_e)^2)^(17/6), k_e = 0.747/L (L the integral length
    scale; k_p = 1.16/L); q_i^2 ~ E(k_i) k_i, sum q_i^2 = 1; direction of k_i
    uniform on the sphere (2D: on the xy circle), sigma_i a unit vector
    perpendicular to k_i (3D: uniform angle about k_i; 2D: k_i turned by +90 deg
    in the xy-plane), so each mode and u' are divergence free; psi_i uniform in
    [0, 2 pi); omega_i = I Ub |k_i| g_i, g_i standard normal (decorrelation at
    the eddy-turnover rate, on top of the convection with Ub along n).
    The rms is the total one: <|u'|^2> = (I Ub)^2 (space-time average, the
    cross terms of distinct modes averaging out), i.e. k = (I Ub)^2/2 and each
    of the dim components has rms I Ub/sqrt(dim).
    The mode table is drawn once from std::mt19937_64(seed) through this file's
    own uniform and Box-Muller transforms of the raw 64-bit output (not the
    implementation-defined std:: distributions): u' is a pure function of
    (x, t, seed), identical on every platform with the same libm. The kernel
    filters scales below ~2h; the caller checks L >= 4h.

Usage (the 'profile' of an inlet; the ramp is a sibling function1)
    profile { type uniform;   mean 0.1; }
    profile { type laminar;   mean 0.1; }
    profile { type turbulent; mean 2; law powerLaw; n 7; }
    profile { type turbulent; mean 2; law logLaw;
              fluctuations { intensity 0.05; lengthScale 2e-4; modes 64; seed 1; } }
    profile { type table; mean 0.1; file "<constant>/inletProfile.dat"; coordinate r; }

    auto p = inletProfile::read(d.subDict("profile"), footprint, nu, caseDir);
    Vec3 u = p.velocity(x, t, ramp.value(t));

    | keyword      | description                               | required | default |
    | type         | uniform laminar turbulent table           | yes      |         |
    | mean         | Ub > 0, area mean [m/s]                   | yes (1)  |         |
    | law          | powerLaw logLaw (turbulent)               | yes      |         |
    | n            | power-law exponent > 0 (powerLaw)         | no       | 7       |
    | file         | table file: "<constant>/f", "<case>/f",   | yes      |         |
    |              | relative to the case, or absolute (table) |          |         |
    | coordinate   | r eta (table; valid ones above)           | no       | (2)     |
    | normalise    | scale the table to mean (table)           | no       | yes     |
    | fluctuations | sub-dictionary, below                     | no       | none    |
    (1) not allowed for a table with normalise no (its mean is the table's).
    (2) eta for a rectangle, r for a disc or annulus.
    Table file: two columns c U, separated by blanks or commas, c strictly
    increasing, at least two rows; '#' and '//' start a comment.

    fluctuations:
    | keyword     | description                    | required | default |
    | intensity   | I >= 0, rms of u' over Ub      | yes      |         |
    | lengthScale | L > 0, integral length [m]     | yes      |         |
    | modes       | N >= 1                         | no       | 64      |
    | seed        | seed of the mode table         | no       | 1       |
\*---------------------------------------------------------------------------*/
#pragma once

#include "dictionary.H"
#include "patchFootprint.H"
#include "primitives.H"

#include <filesystem>
#include <string>
#include <vector>

namespace sph
{

class inletProfile
{
public:
    enum class kind { uniform, laminar, turbulent, table };

    //- From the 'profile' dictionary, the footprint, nu of the phase (used by
    //  logLaw) and the case directory (for a table file). Fatal (IO) on bad input.
    static inletProfile read(const dictionary& profileDict, const patchFootprint& fp, scalar nu,
                             const std::filesystem::path& caseDir);

    //- U(xi) along the normal: no ramp, no fluctuation
    scalar meanNormal(const Vec3& x) const;

    //- u'(x, t) in global coordinates (0 without fluctuations), no ramp
    Vec3 fluctuation(const Vec3& x, scalar t) const;

    //- ramp (U(xi) n + u'(x, t)), global coordinates
    Vec3 velocity(const Vec3& x, scalar t, scalar ramp) const;

    //- The area mean Ub of U over the footprint
    scalar mean() const { return mean_; }

    kind type() const { return kind_; }
    bool fluctuating() const { return !modes_.empty(); }
    //- Friction velocity of logLaw (0 otherwise)
    scalar uTau() const { return uTau_; }
    //- One line for the log, e.g. "laminar channel profile in each slot (2D annulus), mean 0.1"
    std::string describe() const;

private:
    struct mode { Vec3 k, sigma; scalar amplitude, phase, omega; };

    kind kind_ = kind::uniform;
    patchFootprint fp_;
    scalar mean_ = 0;

    // the 1D profile domain qLo <= q <= qHi, weight q (axisymmetric) or 1
    scalar qLo_ = 0, qHi_ = 0, qSplit_ = 0;
    bool axisymmetric_ = false, wallLo_ = false;

    bool logLaw_ = false;
    scalar n_ = 7, uc_ = 0, uTau_ = 0, nu_ = 0;

    std::vector<scalar> tableC_, tableU_;
    bool tableEta_ = false;
    scalar tableScale_ = 1;

    std::vector<mode> modes_;

    scalar q(const Vec3& x) const;
    //- Distance y to the nearer wall and the depth delta of that side
    void wallDistance(scalar q, scalar& y, scalar& delta) const;
    scalar tableValue(scalar c) const;
};

} // namespace sph
