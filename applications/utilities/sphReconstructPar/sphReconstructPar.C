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
    processors, the boundary state is processor0's. Checked, each a fatal error
    naming the file: the processor directories are processor0 .. N-1, all of
    them and no others (N: the files' nProcessors attribute, else numberOfSubdomains
    of system/decomposeParDict); each file is its directory's processor of N;
    its time is its directory's; the files agree on the time, time index, phases,
    patches and dimension; the particles add up to the total the decomposition
    recorded (nTotal); no particle id is on two processors.
\*---------------------------------------------------------------------------*/
#include "argList.H"
#include "dictionary.H"
#include "error.H"
#include "particleIO.H"
#include "runTime.H"
#include "timeSelection.H"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iostream>
#include <numeric>

using namespace sph;
namespace fs = std::filesystem;

namespace
{

//- The processor number of a directory name processor<N> (-1: not one)
int processorNumber(const std::string& name)
{
    if (name.rfind("processor", 0) != 0 || name.size() == 9) return -1;
    for (std::size_t i = 9; i < name.size(); ++i) if (!std::isdigit((unsigned char)name[i])) return -1;
    return std::atoi(name.c_str() + 9);
}

} // namespace

int main(int argc, char** argv)
try
{
    argList args(argc, argv, "sphReconstructPar", "Merge the processor directories of a case back into it");
    addTimeOptions(args);
    args.addBoolOption("newTimes", "Only the times the case does not hold yet");
    args.parse();
    printBanner(std::cout, args);
    {
        const fs::path& caseDir = args.casePath();
        runTime rt(caseDir);
        std::vector<int> present;
        for (const auto& e : fs::directory_iterator(caseDir))
            if (e.is_directory() && processorNumber(e.path().filename().string()) >= 0)
                present.push_back(processorNumber(e.path().filename().string()));
        std::sort(present.begin(), present.end());
        if (present.empty())
            fatalError("Case " + caseDir.string() + " has no processor directories: nothing to reconstruct "
                       "(run sphDecomposePar and a parallel run first)", "sphReconstructPar");
        // the number of processors: what the files say, else decomposeParDict
        int nProcs = 0;
        std::string nFrom;
        {
            const fs::path first = caseDir / ("processor" + std::to_string(present[0]));
            const auto t = listTimes(first);
            if (!t.empty())
            {
                particleFields part;
                particleFileMeta m;
                readParticleFile(first / t[0].second / "particles.hdf", part, m);
                nProcs = m.nProcessors;
                nFrom = "the nProcessors attribute of " + (first / t[0].second / "particles.hdf").string();
            }
            const fs::path dictFile = caseDir / "system" / "decomposeParDict";
            if (nProcs <= 0 && fs::exists(dictFile))
            {
                nProcs = dictionary::read(dictFile).get<int>("numberOfSubdomains");
                nFrom = "numberOfSubdomains of " + dictFile.string();
            }
            if (nProcs <= 0)
            {
                nProcs = present.back() + 1;
                nFrom = "the processor directories";
            }
        }
        for (int p = 0; p < nProcs; ++p)
            if (!std::binary_search(present.begin(), present.end(), p))
                fatalError(msg() << "Processor directory " << (caseDir / ("processor" + std::to_string(p)))
                           << " is missing: the case was decomposed into " << nProcs << " processors (" << nFrom
                           << "), and a reconstruction without it would lose its particles. Restore it, or "
                           "decompose again (sphDecomposePar -force)", "sphReconstructPar");
        if (present.back() >= nProcs)
            fatalError(msg() << "Processor directory " << (caseDir / ("processor" + std::to_string(present.back())))
                       << " does not belong to the decomposition into " << nProcs << " processors (" << nFrom
                       << "): remove the processor directories of another decomposition, or decompose again "
                       "(sphDecomposePar -force)", "sphReconstructPar");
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
            label counted = 0;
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
                if ((m.processor >= 0 && m.processor != p) || (m.nProcessors > 0 && m.nProcessors != nProcs))
                    fatalError(msg() << "Processor file " << file << " is processor " << m.processor << " of "
                               << m.nProcessors << ", not " << p << " of " << nProcs << " (" << nFrom << "): it was "
                               "copied from another decomposition; decompose again (sphDecomposePar -force)",
                               "sphReconstructPar");
                // a time name has timePrecision digits: the file's time rounds to it
                if (std::abs(m.time - t) > 1e-5*std::abs(t))
                    fatalError(msg() << "Processor file " << file << " holds time " << m.time << ", not its directory's "
                               << name << ": it was copied from another time; decompose again "
                               "(sphDecomposePar -force)", "sphReconstructPar");
                if (p == 0) meta = m;
                else
                {
                    if (m.time != meta.time || m.timeIndex != meta.timeIndex || m.phases != meta.phases
                        || m.patches != meta.patches || m.dimension != meta.dimension || m.nTotal != meta.nTotal)
                        fatalError("Processor file " + file.string() + " disagrees with processor0's on the time, "
                                   "time index, phases, patches, dimension or total particle count: the processor "
                                   "files are of different times or decompositions; decompose again "
                                   "(sphDecomposePar -force)", "sphReconstructPar");
                    meta.nextId = std::max(meta.nextId, m.nextId);
                    meta.evaluated = meta.evaluated && m.evaluated;
                }
                counted += label(part.size());
                all.append(part);
            }
            if (meta.nTotal >= 0 && counted != meta.nTotal)
                fatalError(msg() << "The processor files of time " << name << " hold " << counted << " particles, but "
                           "the decomposition wrote " << meta.nTotal << " (nTotal of " << (caseDir / "processor0" / name
                           / "particles.hdf") << "): a processor file was replaced or damaged; decompose again "
                           "(sphDecomposePar -force)", "sphReconstructPar");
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
            meta.nTotal = -1;
            writeTimeDirectory(caseDir, name, all, meta, true, rt.writeVtp());
            std::cout << "Time = " << name << "  " << all.size() << " particles\n";
        }
        std::cout << "\nEnd\n\n";
    }
    return 0;
}
catch (...)
{
    return fatalExit();
}
