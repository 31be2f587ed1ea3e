// Speed of the droplet labelling (labelDroplets, dropletLabelling.H) on a synthetic
// 3D spray: not a test, it prints figures.
//
//     benchDroplets N [N2 ...]                         serial
//     mpirun -np 2 benchDroplets -parallel N [...]     each rank holds the particles of its half (x)
//     benchDroplets -periodic N [...]                  the spray's box periodic in x, y and z (a
//                                                      lattice spacing across each face: the outer
//                                                      droplets join their images)
//
// N particles in droplets of radius 6 dx (a cubic lattice of spacing dx inside each,
// about 900 particles), their centres on a grid 16 dx apart, so that the cut at
// the middle plane splits a row of droplets between the ranks (labels to merge).
#include "dropletLabelling.H"
#include "Pstream.H"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace sph;

namespace
{

//- The particles of the spray that lie in this rank's half (x < 0 or x >= 0)
particleFields spray(std::size_t N, scalar dx, std::size_t& nTotal)
{
    const int R = 6, pitch = 16;
    std::vector<Vec3> shape;                 // one droplet's lattice offsets
    for (int i = -R; i <= R; ++i)
        for (int j = -R; j <= R; ++j)
            for (int k = -R; k <= R; ++k)
                if (i*i + j*j + k*k <= R*R) shape.push_back(Vec3(i, j, k));
    const std::size_t nDrops = (N + shape.size() - 1)/shape.size();
    const long side = std::lround(std::ceil(std::cbrt(double(nDrops))));
    particleFields P;
    nTotal = 0;
    const int me = Pstream::myProcNo(), nP = Pstream::nProcs();
    for (std::size_t d = 0; d < nDrops; ++d)
    {
        // centres shifted by half a pitch in x: the middle plane x = 0 cuts a row of droplets
        const Vec3 c((long(d % side) - side/2)*pitch + 0.5, long((d/side) % side)*pitch, long(d/(side*side))*pitch);
        for (std::size_t q = 0; q < shape.size(); ++q, ++nTotal)
        {
            const Vec3 x = dx*(c + shape[q]);
            if (nP > 1 && (x.x >= 0) != (me == 1)) continue;
            P.id.push_back(label(nTotal));
            P.x.push_back(x.x); P.y.push_back(x.y); P.z.push_back(x.z);
        }
    }
    const std::size_t n = P.id.size();
    P.kind.assign(n, 0); P.phase.assign(n, 0); P.patch.assign(n, -1);
    P.m.assign(n, 1000*dx*dx*dx); P.rho.assign(n, 1000);
    P.ux.assign(n, 1); P.uy.assign(n, 0); P.uz.assign(n, 0);
    P.nOwned = n;
    return P;
}

} // namespace

int main(int argc, char** argv)
{
    Pstream::start(argc, argv);
    if (Pstream::parRun() && Pstream::nProcs() != 2) { std::fprintf(stderr, "run on 1 or 2 ranks\n"); return 1; }
    sphModel model;
    model.dim = 3;
    model.dx = 1e-4;
    model.phases.resize(1);
    model.phases[0].name = "water";
    dropletOptions o;
    o.phase = 0;
    const std::vector<double> empty;
    const std::filesystem::path caseDir(".");
    bool periodic = false;
    for (int a = 1; a < argc; ++a) periodic = periodic || std::string(argv[a]) == "-periodic";
    for (int a = 1; a < argc; ++a)
    {
        const std::string s = argv[a];
        if (s == "-parallel" || s == "-periodic") continue;
        std::size_t nTotal = 0;
        const particleFields P = spray(std::size_t(std::atof(s.c_str())), model.dx, nTotal);
        if (periodic)
        {
            // the box of all ranks' particles, half a spacing beyond them
            double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
            for (std::size_t i = 0; i < P.nOwned; ++i)
            {
                const double x[3] = {P.x[i], P.y[i], P.z[i]};
                for (int k = 0; k < 3; ++k) { lo[k] = std::min(lo[k], x[k]); hi[k] = std::max(hi[k], x[k]); }
            }
            for (int k = 0; k < 3; ++k)
            {
                model.domain.min[k] = -Pstream::reduceMax(-lo[k]) - 0.5*model.dx;
                model.domain.max[k] = Pstream::reduceMax(hi[k]) + 0.5*model.dx;
            }
            model.domain.periodic = {true, true, true};
        }
        const runState st{caseDir, model, P, 0, 0, empty};
        Pstream::barrier();
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        const dropletFrame f = labelDroplets(st, o);
        const double cpu = double(std::clock() - c0)/CLOCKS_PER_SEC;
        Pstream::barrier();
        const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // CPU time too: on a loaded machine the wall clock measures the neighbours
        const double cpuMax = Pstream::reduceMax(cpu);
        if (Pstream::master())
            std::printf("%zu particles, %d rank(s): %zu droplets, wall %.3f s (%.3f us per particle), "
                        "CPU %.3f s on the busiest rank\n", nTotal, Pstream::nProcs(), f.rows.size(), sec,
                        1e6*sec/double(nTotal), cpuMax);
    }
    Pstream::finalize();
    return 0;
}
