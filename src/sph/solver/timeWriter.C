#include "timeWriter.H"
#include "Pstream.H"
#include "sphSolver.H"

#include <iostream>

namespace sph
{

void timeWriter::write(runTime& rt, sphSolver& solver, particleFields& P, particleFileMeta& meta)
{
    solver.updateOutputFields();
    meta.time = rt.value();
    meta.timeIndex = rt.timeIndex();
    meta.evaluated = true;
    meta.nextId = solver.nextId();
    meta.boundaryState = solver.boundaryState();
    const std::string name = rt.writeTimeName(rt.value());
    if (Pstream::parRun())
    {
        // one whole file per time, written by all ranks together (parallel HDF5, MPI-IO)
        writeTimeDirectory(caseDir_, name, P, meta, true, rt.writeVtp(), true);
        if (Pstream::master()) removeTimes(caseDir_, rt.purgeable(listTimes(caseDir_)));
        Pstream::barrier();
    }
    else
    {
        writeTimeDirectory(caseDir_, name, P, meta, true, rt.writeVtp());
        removeTimes(caseDir_, rt.purgeable(listTimes(caseDir_)));
    }
    lastWrite_ = name;
    std::cout << "Writing time " << name << "\n" << std::endl;
}

} // namespace sph
