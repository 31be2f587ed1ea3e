/*---------------------------------------------------------------------------*\
Application
    sphDecomposePar

Description
    Splits a case's particles into numberOfSubdomains processor directories,
    as decomposePar does for a mesh: <case>/processorN/<time>/particles.hdf for
    each selected time (default: the first written time; -time, -latestTime),
    each file holding the particles of processor N's subdomain box with the
    box, N and the number of processors as attributes (src/sph/io/particleIO.H).
    The method and its coefficients come from system/decomposeParDict
    (src/sph/parallel/decomposition.H): simple, hierarchical, rcb. The cuts are
    taken from the first selected time and used for every selected time, so a
    particle's processor follows from its position.

    Existing processor directories are a fatal error unless -force (removes
    them first). The log gives each processor's particle counts and box, and
    the imbalance (largest weight over the mean).
\*---------------------------------------------------------------------------*/
#include "argList.H"
#include "decomposition.H"
#include "error.H"
#include "particleIO.H"
#include "runTime.H"
#include "sphModel.H"
#include "timeSelection.H"

#include <iomanip>
#include <iostream>

using namespace sph;
namespace fs = std::filesystem;

int main(int argc, char** argv)
{
    argList args(argc, argv, "sphDecomposePar",
                 "Decompose a case's particles into processor directories (system/decomposeParDict)");
    addTimeOptions(args);
    args.addBoolOption("force", "Remove existing processor directories first");
    args.parse();
    printBanner(std::cout, args);
    try
    {
        const fs::path& caseDir = args.casePath();
        runTime rt(caseDir);
        const sphModel model = sphModel::read(caseDir);
        const dictionary dict = dictionary::read(caseDir / "system" / "decomposeParDict");
        decomposition dec = decomposition::read(dict, model.dim, model.domain.min, model.domain.max);

        std::vector<fs::path> existing;
        for (const auto& e : fs::directory_iterator(caseDir))
            if (e.is_directory() && e.path().filename().string().rfind("processor", 0) == 0) existing.push_back(e.path());
        if (!existing.empty())
        {
            if (!args.found("force"))
                fatalError(msg() << "Case " << caseDir << " is already decomposed (" << existing.size()
                           << " processor directories): remove them, or use -force to replace them",
                           "sphDecomposePar");
            for (const auto& p : existing) fs::remove_all(p);
        }

        const auto times = selectTimes(args, listTimes(caseDir), timeDefault::first);
        if (times.empty())
            fatalError("No time directory with particles in " + caseDir.string() + ": run sphSetParticles first",
                       "sphDecomposePar");
        std::cout << "Decomposing into " << dec.nProcs() << " processors by " << dec.method() << ", "
                  << times.size() << " time(s)\n\n";
        std::vector<int> proc;
        for (std::size_t it = 0; it < times.size(); ++it)
        {
            const auto& [t, name] = times[it];
            particleFields P;
            particleFileMeta meta;
            readParticleFile(caseDir / name / "particles.hdf", P, meta);
            P.nOwned = P.size();
            if (it == 0) proc = dec.decompose(P);
            else
            {
                // the first time's boxes: a particle's processor from its position
                proc.assign(P.size(), 0);
                for (std::size_t i = 0; i < P.size(); ++i) proc[i] = dec.processorOf(Vec3(P.x[i], P.y[i], P.z[i]));
            }
            std::vector<std::vector<std::uint32_t>> members(dec.nProcs());
            for (std::size_t i = 0; i < P.size(); ++i) members[proc[i]].push_back(std::uint32_t(i));
            std::cout << "Time = " << name << "  (" << P.size() << " particles)\n";
            double maxW = 0, sumW = 0;
            for (int p = 0; p < dec.nProcs(); ++p)
            {
                particleFields Q = P;
                Q.permute(members[p]);
                Q.resize(members[p].size());
                Q.nOwned = Q.size();
                particleFileMeta m = meta;
                m.processor = p;
                m.nProcessors = dec.nProcs();
                const auto& b = dec.boxes()[p];
                m.subdomain = {b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z};
                const fs::path pdir = caseDir / ("processor" + std::to_string(p));
                fs::create_directories(pdir);
                writeTimeDirectory(pdir, name, Q, m, true, false);
                writeSeriesIndices(pdir);
                label nF = 0, nW = 0, nB = 0;
                double w = 0;
                for (std::size_t i = 0; i < Q.size(); ++i)
                {
                    const auto k = particleKind(Q.kind[i]);
                    if (k == particleKind::fluid) ++nF; else if (k == particleKind::wall) ++nW; else ++nB;
                    w += decomposition::weight(Q.kind[i]);
                }
                maxW = std::max(maxW, w);
                sumW += w;
                std::cout << "    processor" << std::left << std::setw(4) << p << std::right << " fluid " << std::setw(9)
                          << nF << "  wall " << std::setw(8) << nW << "  buffer " << std::setw(7) << nB << "  box ("
                          << b.min.x << " " << b.min.y << " " << b.min.z << ") (" << b.max.x << " " << b.max.y << " "
                          << b.max.z << ")\n";
            }
            std::cout << "    imbalance (largest weight / mean, wall particles counted 1/4): "
                      << (sumW > 0 ? maxW/(sumW/dec.nProcs()) : 1.0) << "\n\n";
        }
        std::cout << "End\n\n";
    }
    catch (const FatalError& e)
    {
        e.report(std::cerr);
        return 1;
    }
    return 0;
}
