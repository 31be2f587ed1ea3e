/*---------------------------------------------------------------------------*\
  sph4foam: sphLocatePoints

Description
    Reads an OpenFOAM case's polyMesh (sph::foam::polyMesh) and prints the
    cell holding each point (sph::foam::cellLocator; -1 outside): the check
    of the mesh reader and locator against other tools, and their speed.

        sphLocatePoints [-case DIR] [-time T] [-dict FILE] [-points FILE]
                        [-random N] [-info]

        -time T       the mesh of time T's polyMesh where present
        -dict FILE    a dictionary (relative to the case) whose optional
                      meshCase entry names the case holding the mesh
        -points FILE  "x y z" per line; prints one cell index per line
        -random N     N points uniform in the mesh's bounding box; prints the
                      times of reading, building and locating only
        -field NAME   with -points: also print the cell's value of the
                      volScalarField NAME (e.g. alpha.water) of time -time, or
                      of the latest time directory
        -info         print the counts and the total volume
        -cells        print each cell's centre and volume ("x y z V" per line)
\*---------------------------------------------------------------------------*/
#include "argList.H"
#include "cellLocator.H"
#include "dictionary.H"
#include "error.H"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>

using namespace sph;
namespace fs = std::filesystem;

namespace
{

double since(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

int main(int argc, char** argv)
try
{
    argList args(argc, argv, "sphLocatePoints", "Print the cells of an OpenFOAM mesh holding points");
    args.addOption("time", "T", "Use the polyMesh of time T where present");
    args.addOption("dict", "file", "Dictionary (relative to the case) with an optional meshCase entry");
    args.addOption("points", "file", "Points, 'x y z' per line; print one cell index per line");
    args.addOption("random", "N", "Locate N random points in the bounding box; print timings");
    args.addOption("field", "name", "With -points: print each cell's value of this volScalarField too");
    args.addBoolOption("cells", "Print each cell's centre and volume");
    args.addBoolOption("info", "Print the counts and the total volume");
    args.parse();

    fs::path meshCase = args.casePath();
    if (args.found("dict"))
    {
        const dictionary d = dictionary::read(args.casePath() / args.option("dict"));
        meshCase = foam::meshCaseDirectory(d, args.casePath());
    }
    auto t0 = std::chrono::steady_clock::now();
    const foam::polyMesh mesh(meshCase, args.optionOrDefault("time", ""));
    const double tRead = since(t0);
    t0 = std::chrono::steady_clock::now();
    const foam::cellLocator locator(mesh);
    const double tBuild = since(t0);

    if (args.found("info"))
    {
        scalar vol = 0;
        for (scalar v : mesh.cellVolumes()) vol += v;
        std::printf("nPoints %lld\nnFaces %lld\nnInternalFaces %lld\nnCells %lld\nnPatches %zu\nvolume %.17g\n",
                    (long long)mesh.nPoints(), (long long)mesh.nFaces(), (long long)mesh.nInternalFaces(),
                    (long long)mesh.nCells(), mesh.boundary().size(), vol);
    }
    if (args.found("cells"))
    {
        std::string out;
        char buf[128];
        for (label c = 0; c < mesh.nCells(); ++c)
        {
            const Vec3& x = mesh.cellCentres()[std::size_t(c)];
            std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g %.17g\n", x.x, x.y, x.z, mesh.cellVolumes()[std::size_t(c)]);
            out += buf;
        }
        std::fwrite(out.data(), 1, out.size(), stdout);
    }
    if (args.found("points"))
    {
        const fs::path file = args.option("points");
        std::ifstream is(file);
        if (!is)
        {
            fatalError(fileErrorMessage("read", file, errno), "sphLocatePoints");
        }
        std::vector<Vec3> pts;
        Vec3 p;
        while (is >> p.x >> p.y >> p.z) pts.push_back(p);
        const auto cells = locator.findCells(pts);
        std::vector<scalar> field;
        if (args.found("field"))
        {
            const auto times = foam::timeDirectories(meshCase);
            if (!args.found("time") && times.empty())
            {
                fatalError(msg() << "No time directory in " << meshCase.string() << " to read "
                           << args.option("field") << " from.", "sphLocatePoints");
            }
            const std::string time = args.optionOrDefault("time", times.empty() ? "" : times.back());
            field = foam::readVolScalarField(meshCase, time, args.option("field"), mesh.nCells());
        }
        std::string out;
        char buf[40];
        for (label c : cells)
        {
            out += std::to_string(c);
            if (!field.empty())
            {
                std::snprintf(buf, sizeof buf, " %.17g", c >= 0 ? field[std::size_t(c)] : 0.0);
                out += buf;
            }
            out += '\n';
        }
        std::fwrite(out.data(), 1, out.size(), stdout);
    }
    if (args.found("random"))
    {
        const std::size_t n = std::stoull(args.option("random"));
        Vec3 lo = mesh.points()[0], hi = lo;
        for (const Vec3& q : mesh.points())
            for (int d = 0; d < 3; ++d) { lo[d] = std::min(lo[d], q[d]); hi[d] = std::max(hi[d], q[d]); }
        std::mt19937_64 gen(1);
        std::uniform_real_distribution<scalar> u(0, 1);
        std::vector<Vec3> pts(n);
        for (Vec3& q : pts) q = Vec3(lo.x + u(gen) * (hi.x - lo.x), lo.y + u(gen) * (hi.y - lo.y), lo.z + u(gen) * (hi.z - lo.z));
        t0 = std::chrono::steady_clock::now();
        const auto cells = locator.findCells(pts);
        const double tLocate = since(t0);
        std::size_t found = 0;
        for (label c : cells) found += c >= 0;
        std::printf("cells %lld  read %.3f s  build %.3f s  locate %zu points %.3f s  (%zu inside)\n",
                    (long long)mesh.nCells(), tRead, tBuild, n, tLocate, found);
    }
    return 0;
}
catch (...)
{
    return fatalExit();
}
