/*---------------------------------------------------------------------------*\
  sph4foam: unit tests of the inlet velocity profiles and time functions
  (sphModels: boundaries/inletProfile, boundaries/function1).

  - the area mean of U over the footprint equals the requested mean for every
    type and footprint (2D and 3D rectangle, disc, annulus), by a midpoint
    quadrature over the footprint in global coordinates written here;
  - laminar: zero on the walls, channel/pipe centre values, the annulus maximum
    at r_m^2 = (Ro^2 - Ri^2)/(2 ln(Ro/Ri));
  - powerLaw: Ub/Uc = 2n^2/((n+1)(2n+1)) (pipe), n/(n+1) (channel);
    logLaw: u+ = y+ in the viscous sublayer;
  - table: values at the nodes, linear between, clamped, the path forms;
  - function1: every form, defaults, errors;
  - fluctuations: rms, divergence by central differences, determinism in the seed;
  - error cases: FatalError naming the entry and the valid choices.
\*---------------------------------------------------------------------------*/
#include "dictionary.H"
#include "function1.H"
#include "inletProfile.H"
#include "patchFootprint.H"

#include "testHelpers.H"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

using namespace sph;
namespace fs = std::filesystem;

namespace
{

constexpr scalar pi = 3.14159265358979323846;

using test::fatalOf;

bool contains(const std::string& text, const std::string& part)
{
    return text.find(part) != std::string::npos;
}

patchFootprint footprint(const std::string& body, int dim)
{
    const dictionary d = dictionary::parse("geometry { " + body + " }", "case/system/openBoundaryDict");
    return patchFootprint::read(d.subDict("geometry"), dim);
}

inletProfile profile(const std::string& body, const patchFootprint& fp, scalar nu = 1e-6,
                     const fs::path& caseDir = "case")
{
    const dictionary d = dictionary::parse("profile { " + body + " }", "case/system/openBoundaryDict");
    return inletProfile::read(d.subDict("profile"), fp, nu, caseDir);
}

function1 func(const std::string& text, scalar deflt = 1)
{
    const dictionary d = dictionary::parse(text, "case/system/openBoundaryDict");
    return function1::read(d, "ramp", deflt);
}

struct namedFootprint { std::string name; patchFootprint fp; };

//- The six footprints, oblique where possible (global coordinates exercised)
std::vector<namedFootprint> footprints()
{
    return {
        {"rectangle2D", footprint("type rectangle; centre (0.1 0.2 0); normal (1 1 0); halfExtents (1e-3 0 0);", 2)},
        {"disc2D", footprint("type disc; centre (0 0.3 0); normal (0 1 0); radius 1.5e-3;", 2)},
        {"annulus2D", footprint("type annulus; centre (0 0 0); normal (1 0 0); innerRadius 1e-3; outerRadius 3e-3;", 2)},
        {"rectangle3D", footprint("type rectangle; centre (0 0 0.1); normal (1 1 1); e1 (1 -1 0); halfExtents (1e-3 2e-3 0);", 3)},
        {"disc3D", footprint("type disc; centre (0.1 0 0); normal (1 2 3); radius 1e-3;", 3)},
        {"annulus3D", footprint("type annulus; centre (0 0 0); normal (0 0 1); innerRadius 0.3e-3; outerRadius 1e-3;", 3)},
    };
}

//- Area mean of f over the footprint: midpoint rule in global coordinates
//  (2D: along e1 over the segment or both slots; 3D rectangle: eta x zeta;
//  disc/annulus: polar r dr dtheta), fine in the profile coordinate
scalar areaMean(const patchFootprint& fp, const std::function<scalar(const Vec3&)>& f)
{
    const int nq = 20000;
    scalar sum = 0, area = 0;
    auto across = [&](scalar a, scalar b, int n, const std::function<void(scalar, scalar)>& g)
    {
        const scalar h = (b - a)/n;
        for (int i = 0; i < n; ++i) g(a + (i + 0.5)*h, h);
    };
    if (fp.dim == 2)
    {
        std::vector<std::pair<scalar, scalar>> spans;
        if (fp.type == patchFootprint::shape::annulus)
            spans = {{-fp.outerRadius, -fp.innerRadius}, {fp.innerRadius, fp.outerRadius}};
        else
        {
            const scalar a = fp.type == patchFootprint::shape::rectangle ? fp.halfA : fp.radius;
            spans = {{-a, a}};
        }
        for (const auto& [a, b] : spans)
            across(a, b, nq, [&](scalar eta, scalar h) { sum += h*f(fp.centre + eta*fp.e1); area += h; });
    }
    else if (fp.type == patchFootprint::shape::rectangle)
    {
        across(-fp.halfA, fp.halfA, nq/4, [&](scalar eta, scalar h)
        {
            across(-fp.halfB, fp.halfB, 7, [&](scalar zeta, scalar k)
            { sum += h*k*f(fp.centre + eta*fp.e1 + zeta*fp.e2); area += h*k; });
        });
    }
    else
    {
        const scalar ri = fp.type == patchFootprint::shape::disc ? 0 : fp.innerRadius;
        const scalar ro = fp.type == patchFootprint::shape::disc ? fp.radius : fp.outerRadius;
        across(ri, ro, nq/4, [&](scalar r, scalar h)
        {
            across(0, 2*pi, 12, [&](scalar th, scalar k)
            {
                sum += r*h*k*f(fp.centre + r*(std::cos(th)*fp.e1 + std::sin(th)*fp.e2));
                area += r*h*k;
            });
        });
    }
    return sum/area;
}

//- A temporary case directory with constant/, removed at the end
class tempCase
{
public:
    tempCase() : dir_(fs::temp_directory_path()/("sph4foam_testInletProfiles_" + std::to_string(::getpid())))
    {
        fs::create_directories(dir_/"constant");
    }
    ~tempCase() { std::error_code ec; fs::remove_all(dir_, ec); }
    const fs::path& dir() const { return dir_; }
    void write(const std::string& name, const std::string& text) const { std::ofstream(dir_/name) << text; }
private:
    fs::path dir_;
};

} // namespace


// * * * * * * * * * * * * * * * * function1 * * * * * * * * * * * * * * * //

TEST(Function1, ConstantForms)
{
    EXPECT_EQ(func("ramp 0.7;").value(3), 0.7);
    EXPECT_EQ(func("ramp constant 2.5;").value(-1), 2.5);
    EXPECT_EQ(func("ramp { type constant; value 3; }").value(0), 3);
    EXPECT_EQ(func("other 1;", 0.25).value(10), 0.25);            // absent: the default
    EXPECT_EQ(func("ramp -2;").value(0), -2);
}

TEST(Function1, Ramps)
{
    for (const std::string text : {"ramp linearRamp { start 0.1; duration 0.2; };",
                                   "ramp { type linearRamp; start 0.1; duration 0.2; }",
                                   "ramp linearRamp; rampCoeffs { start 0.1; duration 0.2; }"})
    {
        SCOPED_TRACE(text);
        const function1 f = func(text);
        EXPECT_EQ(f.type(), function1::kind::linearRamp);
        EXPECT_EQ(f.value(0), 0);
        EXPECT_EQ(f.value(0.1), 0);
        EXPECT_NEAR(f.value(0.15), 0.25, 1e-14);
        EXPECT_NEAR(f.value(0.2), 0.5, 1e-14);
        EXPECT_EQ(f.value(0.31), 1);
        EXPECT_EQ(f.value(5), 1);
    }
    const function1 c = func("ramp halfCosineRamp { duration 0.01; };     other 1;");   // start 0
    EXPECT_EQ(c.value(-1), 0);
    EXPECT_NEAR(c.value(0.0025), 0.5*(1 - std::cos(pi/4)), 1e-14);
    EXPECT_NEAR(c.value(0.005), 0.5, 1e-14);
    EXPECT_EQ(c.value(0.01), 1);
    EXPECT_EQ(c.value(1), 1);
    // multi-line inline block: the entries keep their lines
    const function1 m = func("ramp halfCosineRamp\n{\n    start 1;\n    duration 2;\n};\n");
    EXPECT_NEAR(m.value(2), 0.5, 1e-14);
}

TEST(Function1, Table)
{
    for (const std::string text : {"ramp table ((0 0) (0.01 1) (0.03 0.5));",
                                   "ramp table 3((0 0) (0.01 1) (0.03 0.5));",
                                   "ramp { type table; values ((0 0) (0.01 1) (0.03 0.5)); }"})
    {
        SCOPED_TRACE(text);
        const function1 f = func(text);
        EXPECT_EQ(f.value(-1), 0);                          // clamped
        EXPECT_NEAR(f.value(0.005), 0.5, 1e-14);
        EXPECT_EQ(f.value(0.01), 1);
        EXPECT_NEAR(f.value(0.02), 0.75, 1e-14);
        EXPECT_EQ(f.value(0.05), 0.5);                      // clamped
    }
}

TEST(Function1, Errors)
{
    const FatalError e = fatalOf([] { func("ramp sine { frequency 1; };"); });
    EXPECT_TRUE(contains(e.message(), "Unknown ramp type 'sine'")) << e.message();
    EXPECT_EQ(e.entry(), "ramp");
    for (const char* c : {"constant", "linearRamp", "halfCosineRamp", "table"})
    {
        EXPECT_NE(std::find(e.validChoices().begin(), e.validChoices().end(), c), e.validChoices().end()) << c;
        EXPECT_TRUE(contains(e.what(), c));
    }
    const FatalError d = fatalOf([] { func("ramp { type sine; }"); });
    EXPECT_EQ(d.validChoices().size(), 4u);
    EXPECT_EQ(d.entry(), "ramp.type");
    // the inline block without its ';' swallows the next entry
    EXPECT_TRUE(contains(fatalOf([] { func("ramp linearRamp { duration 1; }\npressure 0;"); }).message(),
                         "missing ';' after '}'"));
    EXPECT_EQ(fatalOf([] { func("ramp linearRamp { duration 1; speed 2; };"); }).entry(), "ramp.speed");
    {
        const FatalError e = fatalOf([] { func("ramp linearRamp { start 1; };"); });
        EXPECT_TRUE(contains(e.message(), "Entry 'duration' not found in dictionary \"case/system/openBoundaryDict/ramp\""))
            << e.message();
        EXPECT_EQ(e.entry(), "ramp");
    }
    EXPECT_TRUE(contains(fatalOf([] { func("ramp linearRamp { duration 0; };"); }).message(), "positive"));
    EXPECT_TRUE(contains(fatalOf([] { func("ramp linearRamp;"); }).message(), "rampCoeffs"));
    EXPECT_TRUE(contains(fatalOf([] { func("ramp table ((0 0) (0 1));"); }).message(), "must increase"));
    EXPECT_TRUE(contains(fatalOf([] { func("ramp table ((0 0 1));"); }).message(), "pair"));
    EXPECT_TRUE(contains(fatalOf([] { func("ramp table 3((0 0));"); }).message(), "count"));
    EXPECT_TRUE(contains(fatalOf([] { func("ramp constant;"); }).message(), "one number"));
    fatalOf([] { func("ramp 1 2;"); });
}


// * * * * * * * * * * * * * * * * Profiles  * * * * * * * * * * * * * * * //

TEST(InletProfile, AreaMeanEqualsMean)
{
    const tempCase tc;
    // bumpy tables, wider than every footprint (clamped beyond)
    tc.write("constant/profileR.dat", "# r U\n0 1.0\n0.4e-3 0.9\n0.8e-3, 1.3\n1.2e-3 0.2 // comment\n\n"
                                      "2e-3 0.6\n3.2e-3 0.1\n");
    tc.write("constant/profileEta.dat", "-3.2e-3 0\n-1.1e-3 0.7\n-0.2e-3 1\n0.5e-3 1.4\n1.7e-3 0.3\n3.2e-3 0.05\n");
    const std::vector<std::string> bodies{
        "type uniform; mean 0.3;",
        "type laminar; mean 0.3;",
        "type turbulent; mean 2; law powerLaw;",
        "type turbulent; mean 2; law powerLaw; n 5;",
        "type turbulent; mean 2; law logLaw;",
        "type turbulent; mean 0.05; law logLaw;",              // low Reynolds number
        "type table; mean 0.3; file \"<constant>/profileR.dat\";",
        "type table; mean 0.3; file \"constant/profileEta.dat\"; coordinate eta;",
        "type table; file \"<case>/constant/profileR.dat\"; normalise no;",
    };
    for (const namedFootprint& nf : footprints())
    {
        for (const std::string& body : bodies)
        {
            if (contains(body, "Eta") && nf.fp.dim == 3 && nf.fp.type != patchFootprint::shape::rectangle) continue;
            std::string b = body;
            if (nf.fp.dim == 3 && nf.fp.type == patchFootprint::shape::rectangle && contains(b, "profileR"))
                b += " coordinate eta;";                      // r is not a rectangle coordinate in 3D
            SCOPED_TRACE(nf.name + ": " + b);
            const inletProfile p = profile(b, nf.fp, 1e-6, tc.dir());
            if (!contains(b, "normalise no"))
            {
                EXPECT_EQ(p.mean(), contains(b, "mean 2") ? 2 : contains(b, "0.05") ? 0.05 : 0.3);
            }
            const scalar m = areaMean(nf.fp, [&](const Vec3& x) { return p.meanNormal(x); });
            EXPECT_NEAR(m/p.mean(), 1, 1e-4);
            // velocity is U n without fluctuations, times the ramp
            const Vec3 x = nf.fp.centre + 0.4e-3*nf.fp.e1 + (nf.fp.dim == 3 ? 0.1e-3*nf.fp.e2 : Vec3());
            const Vec3 u = p.velocity(x, 0.3, 0.5);
            EXPECT_NEAR(mag(u - 0.5*p.meanNormal(x)*nf.fp.normal), 0, 1e-14);
        }
    }
}

TEST(InletProfile, LaminarWallsAndCentre)
{
    for (const namedFootprint& nf : footprints())
    {
        SCOPED_TRACE(nf.name);
        const patchFootprint& fp = nf.fp;
        const inletProfile p = profile("type laminar; mean 0.2;", fp);
        const Vec3 e2 = fp.dim == 3 ? fp.e2 : Vec3();
        std::vector<std::pair<Vec3, Vec3>> walls;                // point, outward direction
        auto wall = [&](const Vec3& w, scalar out) { walls.push_back({w, out*(w - fp.centre)/mag(w - fp.centre)}); };
        const Vec3 side = fp.dim == 3 ? e2 : fp.e1;
        switch (fp.type)
        {
            case patchFootprint::shape::rectangle:
                wall(fp.centre + fp.halfA*fp.e1, 1);
                wall(fp.centre - fp.halfA*fp.e1 + 0.5*fp.halfB*e2, 1);
                EXPECT_NEAR(p.meanNormal(fp.centre + 0.3*fp.halfB*e2), 0.3, 1e-14);   // 1.5 Ub
                break;
            case patchFootprint::shape::disc:
                wall(fp.centre + fp.radius*fp.e1, 1);
                wall(fp.centre - fp.radius*side, 1);
                EXPECT_NEAR(p.meanNormal(fp.centre), fp.dim == 3 ? 0.4 : 0.3, 1e-14); // 2 Ub pipe, 1.5 Ub channel
                break;
            case patchFootprint::shape::annulus:
                for (scalar s : {1.0, -1.0})
                {
                    wall(fp.centre + s*fp.innerRadius*side, -1);
                    wall(fp.centre + s*fp.outerRadius*side, 1);
                }
                if (fp.dim == 2) { EXPECT_NEAR(p.meanNormal(fp.centre - 2e-3*fp.e1), 0.3, 1e-14); }  // middle of a slot
                break;
        }
        for (const auto& [w, out] : walls)
        {
            EXPECT_NEAR(p.meanNormal(w), 0, 1e-13);
            EXPECT_NEAR(p.meanNormal(w + 2e-4*out), 0, 1e-13);                    // outside: clamped
            EXPECT_GT(p.meanNormal(w - 2e-5*out), 0);
        }
        // any offset along the normal does not matter
        const Vec3 x = fp.centre + 0.9*(fp.type == patchFootprint::shape::annulus ? fp.outerRadius : 1e-3)*fp.e1;
        EXPECT_NEAR(p.meanNormal(x + 1e-3*fp.normal), p.meanNormal(x), 1e-13);
    }
}

TEST(InletProfile, LaminarAnnulusMaximum)
{
    const patchFootprint fp = footprints()[5].fp;
    const scalar Ri = fp.innerRadius, Ro = fp.outerRadius;
    const scalar rm = std::sqrt((Ro*Ro - Ri*Ri)/(2*std::log(Ro/Ri)));
    EXPECT_NEAR(rm/Ro, 0.6147, 1e-4);                        // the design note's value
    const inletProfile p = profile("type laminar; mean 1;", fp);
    scalar best = 0, rBest = 0;
    const int n = 100000;
    for (int i = 0; i <= n; ++i)
    {
        const scalar r = Ri + (Ro - Ri)*i/n;
        const scalar u = p.meanNormal(fp.centre + r*(0.6*fp.e1 + 0.8*fp.e2));
        if (u > best) { best = u; rBest = r; }
    }
    EXPECT_NEAR(rBest, rm, 2*(Ro - Ri)/n);
    // the bracket's area mean is half the denominator (design note check)
    const scalar lam = std::log(Ro/Ri);
    EXPECT_NEAR(best, 2*(Ro*Ro - rm*rm - (Ro*Ro - Ri*Ri)*std::log(Ro/rm)/lam)/(Ro*Ro + Ri*Ri - (Ro*Ro - Ri*Ri)/lam), 1e-9);
}

TEST(InletProfile, PowerLawRatios)
{
    const patchFootprint pipe = footprints()[4].fp, channel = footprints()[0].fp;
    for (scalar n : {7.0, 5.0, 10.0})
    {
        SCOPED_TRACE(n);
        const std::string body = "type turbulent; law powerLaw; mean 1.5; n " + std::to_string(n) + ";";
        const scalar ucPipe = profile(body, pipe).meanNormal(pipe.centre);
        EXPECT_NEAR(1.5/ucPipe, 2*n*n/((n + 1)*(2*n + 1)), 1e-14);
        const scalar ucChannel = profile(body, channel).meanNormal(channel.centre);
        EXPECT_NEAR(1.5/ucChannel, n/(n + 1), 1e-14);
        // U = Uc (1 - r/R)^(1/n)
        const scalar r = 0.37*pipe.radius;
        EXPECT_NEAR(profile(body, pipe).meanNormal(pipe.centre + r*pipe.e2), ucPipe*std::pow(1 - 0.37, 1/n), 1e-12);
    }
    EXPECT_NEAR(2.0*49/(8*15), 0.8167, 1e-4);                // n = 7
}

TEST(InletProfile, LogLawSublayer)
{
    const patchFootprint fp = footprints()[4].fp;
    const scalar nu = 1e-6;
    const inletProfile p = profile("type turbulent; mean 10; law logLaw;", fp, nu);
    const scalar ut = p.uTau();
    ASSERT_GT(ut, 0);
    // u+ = y+ (1 + O(y+^2)) near the wall, the log law far from it
    const scalar yPlus = 0.02, y = yPlus*nu/ut;
    const Vec3 x = fp.centre + (fp.radius - y)*fp.e1;
    EXPECT_NEAR(p.meanNormal(x)/(ut*yPlus), 1, 1e-3);
    const scalar yp = 0.5*fp.radius*ut/nu;                     // y+ in the hundreds
    ASSERT_GT(yp, 100);
    EXPECT_NEAR(p.meanNormal(fp.centre + 0.5*fp.radius*fp.e1)/ut, std::log(1 + 0.41*yp)/0.41 + 7.8, 0.1);
    // walls
    EXPECT_EQ(p.meanNormal(fp.centre + fp.radius*fp.e2), 0);
}

TEST(InletProfile, TableInterpolation)
{
    const tempCase tc;
    tc.write("constant/t.dat", "// eta U\n-1e-3 0\n0 2\n5e-4 1\n");
    const patchFootprint fp = footprints()[0].fp;              // 2D, |eta| <= 1e-3
    const inletProfile p = profile("type table; file \"<constant>/t.dat\"; coordinate eta; normalise no;", fp,
                                   1e-6, tc.dir());
    auto at = [&](scalar eta) { return p.meanNormal(fp.centre + eta*fp.e1); };
    EXPECT_NEAR(at(-1e-3), 0, 1e-12);
    EXPECT_NEAR(at(0), 2, 1e-12);
    EXPECT_NEAR(at(-2.5e-4), 1.5, 1e-12);
    EXPECT_NEAR(at(2.5e-4), 1.5, 1e-12);
    EXPECT_EQ(at(8e-4), 1);                                     // clamped at the last row
    // exact mean of the piecewise-linear table over [-1e-3, 1e-3]
    const scalar exact = (0.5*1e-3*2 + 0.5*5e-4*3 + 5e-4*1)/2e-3;
    EXPECT_NEAR(p.mean(), exact, 1e-14);
    // normalise yes: the same shape, scaled
    const inletProfile q = profile("type table; mean 3; file \"" + (tc.dir()/"constant/t.dat").string()
                                   + "\"; coordinate eta;", fp);
    EXPECT_NEAR(q.meanNormal(fp.centre), 2*3/exact, 1e-12);
    // coordinate r (|eta| in 2D) of the same file: U(|eta|)
    const inletProfile r = profile("type table; file \"<constant>/t.dat\"; normalise no;", fp, 1e-6, tc.dir());
    EXPECT_NEAR(r.meanNormal(fp.centre - 2.5e-4*fp.e1), 1.5, 1e-12);
}

TEST(InletProfile, Fluctuations)
{
    for (int dim : {2, 3})
    {
        SCOPED_TRACE(dim);
        const patchFootprint fp = dim == 2 ? footprints()[0].fp : footprints()[3].fp;
        const scalar Ub = 0.5, I = 0.08, L = 2e-4;
        const std::string body = "type laminar; mean 0.5; fluctuations { intensity 0.08; lengthScale 2e-4; modes 64; seed 7; }";
        const inletProfile p = profile(body, fp);
        ASSERT_TRUE(p.fluctuating());

        // rms over a region of many length scales and over time
        std::mt19937_64 gen(12345);
        std::uniform_real_distribution<scalar> box(-50*L, 50*L), time(0, 100*L/Ub);
        scalar sum2 = 0;
        const int n = 40000;
        for (int i = 0; i < n; ++i)
        {
            const Vec3 x(box(gen), box(gen), dim == 3 ? box(gen) : 0);
            const Vec3 u = p.fluctuation(x, time(gen));
            sum2 += dot(u, u);
        }
        EXPECT_NEAR(std::sqrt(sum2/n)/(I*Ub), 1, 0.05);

        // divergence free: central differences, relative to |grad u'|
        const scalar h = 1e-4*L;
        for (int i = 0; i < 20; ++i)
        {
            const Vec3 x(box(gen), box(gen), dim == 3 ? box(gen) : 0);
            const scalar t = time(gen);
            scalar div = 0, grad2 = 0;
            for (int a = 0; a < dim; ++a)
            {
                Vec3 dx;
                dx[a] = h;
                const Vec3 d = (p.fluctuation(x + dx, t) - p.fluctuation(x - dx, t))/(2*h);
                div += d[a];
                grad2 += dot(d, d);
            }
            EXPECT_LT(std::abs(div), 1e-5*std::sqrt(grad2));
            EXPECT_GT(std::sqrt(grad2), 0.1*I*Ub/L);
            if (dim == 2) { EXPECT_EQ(p.fluctuation(x, t).z, 0); }
        }

        // velocity = ramp (U n + u'), a pure function of (x, t, seed)
        const Vec3 x = fp.centre + 3e-4*fp.e1;
        const scalar t = 0.0123;
        const Vec3 u = p.velocity(x, t, 0.7);
        EXPECT_NEAR(mag(u - 0.7*(p.meanNormal(x)*fp.normal + p.fluctuation(x, t))), 0, 1e-15);
        const Vec3 again = profile(body, fp).velocity(x, t, 0.7);
        EXPECT_EQ(u.x, again.x);
        EXPECT_EQ(u.y, again.y);
        EXPECT_EQ(u.z, again.z);
        std::string other = body;
        other.replace(other.find("seed 7"), 6, "seed 8");
        EXPECT_GT(mag(profile(other, fp).fluctuation(x, t) - p.fluctuation(x, t)), 1e-3*I*Ub);
        // convected with Ub along n: over half a length scale of convection u' decorrelates
        // only slowly (omega ~ I Ub |k|), unlike at a fixed point
        scalar moved2 = 0, fixed2 = 0;
        for (int i = 0; i < 200; ++i)
        {
            const Vec3 y(box(gen), box(gen), dim == 3 ? box(gen) : 0);
            const scalar s = time(gen), dt = 0.5*L/Ub;
            const Vec3 u0 = p.fluctuation(y, s);
            const Vec3 a = p.fluctuation(y + Ub*dt*fp.normal, s + dt) - u0, b = p.fluctuation(y, s + dt) - u0;
            moved2 += dot(a, a);
            fixed2 += dot(b, b);
        }
        EXPECT_LT(moved2, 0.1*fixed2);
        EXPECT_EQ(mag(p.velocity(x, t, 0)), 0);
        EXPECT_FALSE(profile("type laminar; mean 0.5; fluctuations { intensity 0; lengthScale 1; }", fp).fluctuating());
    }
}

TEST(InletProfile, Errors)
{
    const patchFootprint rect3 = footprints()[3].fp, disc3 = footprints()[4].fp;
    {
        const FatalError e = fatalOf([&] { profile("type parabolic; mean 1;", disc3); });
        EXPECT_TRUE(contains(e.message(), "Unknown type 'parabolic'")) << e.message();
        EXPECT_EQ(e.entry(), "profile.type");
        EXPECT_EQ(e.where().file, "case/system/openBoundaryDict");
        for (const char* c : {"uniform", "laminar", "turbulent", "table"})
            EXPECT_NE(std::find(e.validChoices().begin(), e.validChoices().end(), c), e.validChoices().end()) << c;
        EXPECT_TRUE(contains(e.what(), "Valid choices"));
    }
    {
        const FatalError e = fatalOf([&] { profile("type turbulent; mean 1; law kOmega;", disc3); });
        EXPECT_EQ(e.validChoices(), (std::vector<std::string>{"powerLaw", "logLaw"}));
    }
    EXPECT_EQ(fatalOf([&] { profile("type laminar; mean 1; law powerLaw;", disc3); }).entry(), "profile.law");
    EXPECT_EQ(fatalOf([&] { profile("type turbulent; mean 1; law logLaw; n 7;", disc3); }).entry(), "profile.n");
    EXPECT_EQ(fatalOf([&] { profile("type laminar; mean 0;", disc3); }).entry(), "profile.mean");
    EXPECT_TRUE(contains(fatalOf([&] { profile("type laminar;", disc3); }).message(), "Entry 'mean' not found"));
    EXPECT_EQ(fatalOf([&] { profile("type turbulent; mean 1; law powerLaw; n -1;", disc3); }).entry(), "profile.n");
    EXPECT_TRUE(contains(fatalOf([&] { profile("type turbulent; mean 1; law logLaw;", disc3, 0); }).message(), "nu"));
    {
        const FatalError e = fatalOf([&] { profile("type table; mean 1; file \"a.dat\"; coordinate r;", rect3); });
        EXPECT_EQ(e.validChoices(), std::vector<std::string>{"eta"});
    }
    EXPECT_EQ(fatalOf([&] { profile("type table; mean 1; file \"a.dat\"; coordinate eta;", disc3); }).validChoices(),
              std::vector<std::string>{"r"});
    EXPECT_TRUE(contains(fatalOf([&] { profile("type table; mean 1; file \"<constant>/none.dat\";", disc3); }).message(),
                         "Cannot open"));
    const tempCase tc;
    tc.write("constant/bad.dat", "0 1\n1e-3 2\n0.5e-3 3\n");
    tc.write("constant/cols.dat", "0 1\n1e-3 2 3\n");
    tc.write("constant/ok.dat", "0 1\n1e-3 2\n");
    {
        const FatalError e = fatalOf([&] { profile("type table; mean 1; file \"<constant>/bad.dat\";", disc3, 1e-6, tc.dir()); });
        EXPECT_TRUE(contains(e.message(), "must increase"));
        EXPECT_EQ(e.where().line, 3);
        EXPECT_EQ(e.entry(), "profile.file");
    }
    EXPECT_EQ(fatalOf([&] { profile("type table; mean 1; file \"<constant>/cols.dat\";", disc3, 1e-6, tc.dir()); })
                  .where().line, 2);
    EXPECT_EQ(fatalOf([&] { profile("type table; mean 1; file \"<constant>/ok.dat\"; normalise no;", disc3, 1e-6,
                                    tc.dir()); }).entry(), "profile.mean");
    EXPECT_EQ(fatalOf([&] { profile("type laminar; mean 1; fluctuations { intensity 0.1; lengthScale 0; }", disc3); })
                  .entry(), "profile.fluctuations.lengthScale");
    EXPECT_EQ(fatalOf([&] { profile("type laminar; mean 1; fluctuations { intensity 0.1; lengthScale 1; modes 0; }",
                                    disc3); }).entry(), "profile.fluctuations.modes");
    EXPECT_EQ(fatalOf([&] { profile("type laminar; mean 1; fluctuations { intensity 0.1; length 1; }", disc3); })
                  .entry(), "profile.fluctuations.length");
    fatalOf([&] { profile("type laminar; mean 1; fluctuations 0.1;", disc3); });
}

TEST(InletProfile, Describe)
{
    const patchFootprint ann2 = footprints()[2].fp;
    EXPECT_TRUE(contains(profile("type laminar; mean 1;", ann2).describe(), "each slot"));
    EXPECT_TRUE(contains(profile("type turbulent; law logLaw; mean 1;", footprints()[4].fp).describe(), "pipe"));
}
