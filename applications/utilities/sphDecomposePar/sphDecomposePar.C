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

    Each processor file also records the case's total particle count (nTotal),
    which sphReconstructPar checks. Existing processor directories are a fatal
    error unless -force (replaces them). The processor directories are written
    hidden (.processorN.tmp<pid>) and renamed into place only when all of them
    are complete, so a failed decomposition (a full disk) leaves the case as it
    was. More subdomains than particles, or a subdomain without particles, are
    fatal. The log gives each processor's particle counts and box, and the
    imbalance (largest weight over the mean).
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
#include <unistd.h>

using namespace sph;
namespace fs = std::filesystem;

int main(int argc, char** argv)
try
{
    argList args(argc, argv, "sphDecomposePar",
                 "Decompose a case's particles into processor directories (system/decomposeParDict)");
    addTimeOptions(args);
    args.addBoolOption("force", "Remove existing processor directories first");
    args.parse();
    printBanner(std::cout, args);
    {
        const fs::path& caseDir = args.casePath();
        runTime rt(caseDir);
        const sphModel model = sphModel::read(caseDir);
        const dictionary dict = dictionary::read(caseDir / "system" / "decomposeParDict");
        decomposition dec = decomposition::read(dict, model.dim, model.domain.min, model.domain.max);

        std::vector<fs::path> existing;
        for (const auto& e : fs::directory_iterator(caseDir))
            if (e.is_directory() && e.path().filename().string().rfind("processor", 0) == 0) existing.push_back(e.path());
        if (!existing.empty() && !args.found("force"))
            fatalError(msg() << "Case " << caseDir << " is already decomposed (" << existing.size()
                       << " processor directories): remove them, or use -force to replace them",
                       "sphDecomposePar");

        const auto times = selectTimes(args, listTimes(caseDir), timeDefault::first);
        if (times.empty())
            fatalError("No time directory with particles in " + caseDir.string() + ": run sphSetParticles first",
                       "sphDecomposePar");
        std::cout << "Decomposing into " << dec.nProcs() << " processors by " << dec.method() << ", "
                  << times.size() << " time(s)\n\n";
        std::vector<int> proc;
        // hidden until every processor directory is complete
        const std::string pid = std::to_string(::getpid());
        std::vector<fs::path> staged;
        for (int p = 0; p < dec.nProcs(); ++p)
            staged.push_back(caseDir / (".processor" + std::to_string(p) + ".tmp" + pid));
        struct removeStaged
        {
            const std::vector<fs::path>& dirs;
            ~removeStaged() { std::error_code ec; for (const auto& d : dirs) fs::remove_all(d, ec); }
        } cleanup{staged};
        for (std::size_t it = 0; it < times.size(); ++it)
        {
            const auto& [t, name] = times[it];
            particleFields P;
            particleFileMeta meta;
            readParticleFile(caseDir / name / "particles.hdf", P, meta);
            P.nOwned = P.size();
            if (it == 0)
            {
                if (label(P.size()) < dec.nProcs())
                    fatalIOError(msg() << "numberOfSubdomains " << dec.nProcs() << " exceeds the " << P.size()
                                 << " particles of " << (caseDir / name / "particles.hdf")
                                 << ": give at most that many subdomains (a few thousand particles each is usual)",
                                 dict.location("numberOfSubdomains"), dict.scopedKey("numberOfSubdomains"));
                proc = dec.decompose(P);
            }
            else
            {
                // the first time's boxes: a particle's processor from its position
                proc.assign(P.size(), 0);
                for (std::size_t i = 0; i < P.size(); ++i) proc[i] = dec.processorOf(Vec3(P.x[i], P.y[i], P.z[i]));
            }
            std::vector<std::vector<std::uint32_t>> members(dec.nProcs());
            for (std::size_t i = 0; i < P.size(); ++i) members[proc[i]].push_back(std::uint32_t(i));
            for (int p = 0; p < dec.nProcs() && it == 0; ++p)
                if (members[p].empty())
                    fatalIOError(msg() << "subdomain " << p << " of " << dec.nProcs() << " (" << dec.method()
                                 << ") holds no particle of " << (caseDir / name / "particles.hdf")
                                 << ": use fewer subdomains, or another method or n (rcb balances any number)",
                                 dict.location("numberOfSubdomains"), dict.scopedKey("numberOfSubdomains"));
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
                m.nTotal = label(P.size());
                fs::create_directories(staged[p]);
                writeTimeDirectory(staged[p], name, Q, m, true, false);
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
        // all written: replace the old processor directories by the new ones
        for (const auto& p : existing) fs::remove_all(p);
        for (int p = 0; p < dec.nProcs(); ++p) fs::rename(staged[p], caseDir / ("processor" + std::to_string(p)));
        std::cout << "End\n\n";
    }
    return 0;
}
catch (...)
{
    return fatalExit();
}
