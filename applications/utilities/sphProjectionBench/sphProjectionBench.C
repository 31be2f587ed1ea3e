/*---------------------------------------------------------------------------*\
  sph4foam: sphProjectionBench

Description
    The speed of the meshProjection function object's projection (not a
    test: prints figures). Reads the mesh of an OpenFOAM case, fills its
    bounding box with a lattice of N particles (each rank a contiguous slab of
    it, as a decomposition would give), then times projectParticles: the
    deposit (locate each particle's cell, exact sums) and the kernel sum at
    the cell centres, each plain and with the weighted sums of the means, and
    the master's writing of alpha and U. Prints seconds per projection and
    the cost per particle (wall time x ranks x threads / N, comparable with
    the solver's "us per particle-step per core").

        sphProjectionBench -case MESHCASE -particles N [-dim 2|3] [-repeat R]
        mpirun -np 2 sphProjectionBench -parallel -case MESHCASE -particles N

    -dim 2: a one-cell-thick mesh, the particles in its mid-plane (2D SPH).
    The total projected volume (the sum of alpha V_c) is printed as a check:
    the same on any number of ranks, and close to the box's volume.
\*---------------------------------------------------------------------------*/
#include "argList.H"
#include "error.H"
#include "foamFields.H"
#include "meshProjectionSums.H"
#include "Pstream.H"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <omp.h>
#include <unistd.h>

using namespace sph;
namespace fs = std::filesystem;

namespace
{

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

//- This rank's slab of a lattice of about n points filling [lo, hi] (2D: the mid-plane)
particleFields latticeSlab(const Vec3& lo, const Vec3& hi, double n, int dim, scalar& dx)
{
    const Vec3 L = hi - lo;
    dx = dim == 2 ? std::sqrt(L.x*L.y/n) : std::cbrt(L.x*L.y*L.z/n);
    const long long nx = std::llround(L.x/dx), ny = std::llround(L.y/dx), nz = dim == 2 ? 1 : std::llround(L.z/dx);
    const long long total = nx*ny*nz;
    const long long i0 = total*Pstream::myProcNo()/Pstream::nProcs(), i1 = total*(Pstream::myProcNo() + 1)/Pstream::nProcs();
    particleFields P;
    const std::size_t m = std::size_t(i1 - i0);
    // only the fields a projection reads (10 million particles: 720 MB)
    for (auto* v : {&P.x, &P.y, &P.z, &P.ux, &P.uy, &P.uz, &P.m, &P.rho}) v->resize(m);
    P.kind.assign(m, 0);
    P.phase.assign(m, 0);
    const scalar vol = dim == 2 ? dx*dx : dx*dx*dx;
    for (long long g = i0; g < i1; ++g)
    {
        const std::size_t i = std::size_t(g - i0);
        const long long a = g % nx, b = (g/nx) % ny, c = g/(nx*ny);
        P.x[i] = lo.x + (a + 0.5)*dx;
        P.y[i] = lo.y + (b + 0.5)*dx;
        P.z[i] = dim == 2 ? 0.5*(lo.z + hi.z) : lo.z + (c + 0.5)*dx;
        P.ux[i] = std::sin(7*P.y[i]); P.uy[i] = std::cos(5*P.x[i]); P.uz[i] = 0.1;
        P.rho[i] = 1000;
        P.m[i] = 1000*vol;
    }
    P.nOwned = m;
    return P;
}

} // namespace

int main(int argc, char** argv)
try
{
    Pstream::start(argc, argv);
    argList args(argc, argv, "sphProjectionBench", "Time the meshProjection projection on a mesh");
    args.addOption("particles", "N", "Number of particles (default 1e6)");
    args.addOption("dim", "D", "2 (one-cell-thick mesh) or 3 (default)");
    args.addOption("repeat", "R", "Projections timed per method (default 3)");
    args.parse();
    const double n = std::stod(args.optionOrDefault("particles", "1e6"));
    const int dim = std::stoi(args.optionOrDefault("dim", "3"));
    const int repeat = std::stoi(args.optionOrDefault("repeat", "3"));
    const fs::path meshCase = args.casePath();

    double t0 = now();
    const foam::polyMesh mesh(meshCase);
    const double tRead = now() - t0;
    t0 = now();
    const projectionMesh pm(mesh, dim, false, Vec3(), Vec3(0, 0, 1));
    const double tLocator = now() - t0;
    Vec3 lo = mesh.points()[0], hi = lo;
    for (const Vec3& q : mesh.points())
        for (int d = 0; d < 3; ++d) { lo[d] = std::min(lo[d], q[d]); hi[d] = std::max(hi[d], q[d]); }
    scalar dx = 0;
    const particleFields P = latticeSlab(lo, hi, n, dim, dx);
    sphModel model;
    model.dim = dim;
    model.dx = dx;
    model.h = dx;
    model.kernel = kernelType::quintic;
    const long long nTotal = Pstream::reduceSum((long long)P.nOwned);
    const int threads = omp_get_max_threads(), ranks = Pstream::nProcs();
    if (Pstream::master())
        std::printf("%lld cells (read %.2f s, locator %.2f s), %lld particles (%dD, dx %.4g, h = dx, quintic), "
                    "%d rank(s) x %d thread(s)\n", (long long)mesh.nCells(), tRead, tLocator, nTotal, dim, dx,
                    ranks, threads);
    const std::vector<int> slot{0};
    for (const auto method : {projectionMethod::deposit, projectionMethod::kernel})
        for (const bool weighted : {false, true})
        {
            double best = 1e300, sum = 0;
            projectionSums s;
            for (int r = 0; r < repeat; ++r)
            {
                Pstream::barrier();
                t0 = now();
                s = projectParticles(pm, model, P, slot, 1, method, projectionRequest{true, true, weighted});
                Pstream::barrier();
                const double t = now() - t0;
                best = std::min(best, t);
                sum += t;
            }
            // the deposit sums particle volumes; the kernel a volume fraction at the centres
            double volume = 0;
            for (std::size_t c = 0; c < std::size_t(mesh.nCells()); ++c)
                volume += method == projectionMethod::kernel ? s.V[c]*pm.measure()[c] : s.V[c];
            if (Pstream::master())
                std::printf("%-8s %-9s %7.3f s per projection (best %.3f), %6.3f us per particle per core, "
                            "volume %.15g, outside %lld\n", method == projectionMethod::deposit ? "deposit" : "kernel",
                            weighted ? "+weights" : "", sum/repeat, best, 1e6*best*ranks*threads/double(nTotal),
                            volume, s.nOutside);
        }
    if (Pstream::master())
    {
        // what one write adds: alpha and U in ASCII
        const fs::path out = fs::temp_directory_path() / ("sphProjectionBench." + std::to_string(::getpid()));
        std::vector<scalar> a(std::size_t(mesh.nCells()), 0.5);
        std::vector<Vec3> u(std::size_t(mesh.nCells()), Vec3(0.1, -0.2, 0.3));
        t0 = now();
        foam::writeVolField(out, "0", "alpha.water", mesh, a, foam::dimless);
        foam::writeVolField(out, "0", "U.water", mesh, u, foam::dimVelocity);
        const double tWrite = now() - t0;
        const double mb = double(fs::file_size(out / "0" / "alpha.water") + fs::file_size(out / "0" / "U.water"))/1e6;
        fs::remove_all(out);
        std::printf("write alpha and U: %.2f s (%.0f MB ASCII)\n", tWrite, mb);
    }
    Pstream::finalize();
    return 0;
}
catch (...)
{
    return Pstream::fatalExit();
}
