/*---------------------------------------------------------------------------*\
Application
    sphSetParticles

Description
    Fills the phases and walls of a case on a lattice from the geometric
    regions of system/sphSetParticlesDict and writes the initial time
    (startTime of system/controlDict, usually 0) as particle files.
    The SPH counterpart of blockMesh + setFields.
\*---------------------------------------------------------------------------*/
#include "argList.H"
#include "error.H"
#include "latticeFill.H"
#include "particleIO.H"
#include "runTime.H"
#include "sphModel.H"

#include <iostream>

using namespace sph;

int main(int argc, char** argv)
try
{
    argList args(argc, argv, "sphSetParticles",
                 "Create the initial particles of a case from system/sphSetParticlesDict");
    args.parse();
    printBanner(std::cout, args);
    {
        const auto& caseDir = args.casePath();
        runTime rt(caseDir);
        const sphModel model = sphModel::read(caseDir);
        particleFields P;
        fillLattice(caseDir, model, P, std::cout);

        particleFileMeta meta;
        meta.time = rt.startTime();
        meta.timeIndex = 0;
        meta.dimension = model.dim;
        meta.dx = model.dx;
        meta.evaluated = false;
        for (const auto& ph : model.phases) meta.phases.push_back(ph.name);
        meta.patches = model.patchNames();
        const std::string name = rt.timeName(rt.startTime());
        removeIncompleteWrites(caseDir);
        writeTimeDirectory(caseDir, name, P, meta, true, rt.writeVtp());
        std::cout << "\nWriting " << P.size() << " particles to " << (caseDir / name).string() << "\n\nEnd\n\n";
    }
    return 0;
}
catch (...)
{
    return fatalExit();
}
