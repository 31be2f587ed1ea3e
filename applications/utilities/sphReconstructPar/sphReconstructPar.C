/*---------------------------------------------------------------------------*\
Application
    sphReconstructPar

Description
    Merges the processor directories of a decomposed case back into the case,
    as reconstructPar does: for each selected time of processor0 (default: all;
    -time, -latestTime; -newTimes skips times the case already holds) the
    particles of every processorN/<time>/particles.hdf are gathered into
    <case>/<time>/particles.hdf (and .vtp when controlDict's particleFormats
    asks), ordered by id, written atomically. nextId is the largest over the
    processors, the boundary state is processor0's. A time missing on some
    processor, or files that disagree on the time, phases or patches, are a
    fatal error naming the file.
\*---------------------------------------------------------------------------*/
#include "argList.H"
#include "error.H"
#include "particleIO.H"
#include "runTime.H"
#include "timeSelection.H"

#include <algorithm>
#include <iostream>
#include <numeric>

using namespace sph;
namespace fs = std::filesystem;

int main(int argc, char** argv)
{
    argList args(argc, argv, "sphReconstructPar", "Merge the processor directories of a case back into it");
    addTimeOptions(args);
    args.addBoolOption("newTimes", "Only the times the case does not hold yet");
    args.parse();
    printBanner(std::cout, args);
    try
    {
        const fs::path& caseDir = args.casePath();
        runTime rt(caseDir);
        int nProcs = 0;
        while (fs::is_directory(caseDir / ("processor" + std::to_string(nProcs)))) ++nProcs;
        if (nProcs == 0)
            fatalError("Case " + caseDir.string() + " has no processor directories: nothing to reconstruct "
                       "(run sphDecomposePar and a parallel run first)", "sphReconstructPar");
        const auto times = selectTimes(args, listTimes(caseDir / "processor0"), timeDefault::all);
        const auto have = listTimes(caseDir);
        std::cout << "Reconstructing " << times.size() << " time(s) from " << nProcs << " processors\n\n";
        for (const auto& [t, name] : times)
        {
            if (args.found("newTimes")
                && std::any_of(have.begin(), have.end(), [&](const auto& h) { return h.second == name; }))
                continue;
            particleFields all;
            particleFileMeta meta;
            for (int p = 0; p < nProcs; ++p)
            {
                const fs::path file = caseDir / ("processor" + std::to_string(p)) / name / "particles.hdf";
                if (!fs::exists(file))
                    fatalError("Time " + name + " is missing on processor" + std::to_string(p) + " (" + file.string()
                               + "): the run did not write it on every processor; select other times with -time",
                               "sphReconstructPar");
                particleFields part;
                particleFileMeta m;
                readParticleFile(file, part, m);
                if (p == 0) meta = m;
                else
                {
                    if (m.time != meta.time || m.phases != meta.phases || m.patches != meta.patches
                        || m.dimension != meta.dimension)
                        fatalError("Processor file " + file.string() + " disagrees with processor0's on the time, "
                                   "phases, patches or dimension: the decomposition is inconsistent", "sphReconstructPar");
                    meta.nextId = std::max(meta.nextId, m.nextId);
                    meta.evaluated = meta.evaluated && m.evaluated;
                }
                all.append(part);
            }
            std::vector<std::uint32_t> order(all.size());
            std::iota(order.begin(), order.end(), 0u);
            std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return all.id[a] < all.id[b]; });
            all.permute(order);
            for (std::size_t i = 1; i < all.size(); ++i)
                if (all.id[i] == all.id[i - 1])
                    fatalError(msg() << "Particle id " << all.id[i] << " is held by two processors at time " << name
                               << ": the processor files are inconsistent", "sphReconstructPar");
            all.nOwned = all.size();
            meta.processor = -1;
            meta.nProcessors = 0;
            meta.subdomain.clear();
            writeTimeDirectory(caseDir, name, all, meta, true, rt.writeVtp());
            std::cout << "Time = " << name << "  " << all.size() << " particles\n";
        }
        writeSeriesIndices(caseDir);
        std::cout << "\nEnd\n\n";
    }
    catch (const FatalError& e)
    {
        e.report(std::cerr);
        return 1;
    }
    return 0;
}
