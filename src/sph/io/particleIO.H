/*---------------------------------------------------------------------------*\
  sph4foam: particle files that ParaView and PyVista open directly.

Description
    A write time <case>/<time>/ holds
        particles.hdf   VTKHDF 1.0 UnstructuredGrid (HDF5): one VTK_VERTEX cell per
                        particle, all fields in double precision plus int64 ids;
                        opened by PyVista (pyvista.read) and ParaView >= 5.11. It is
                        also the restart file: it holds the full integrator state.
        particles.vtp   (writeFormat containing vtp) VTK XML PolyData, raw appended
                        binary, for any VTK/ParaView version
    and the case keeps two time-series indices, rewritten at every write:
        particles.hdf.series   ParaView's JSON file-series index of the .hdf files
        particles.pvd          ParaView collection of the .vtp files (ParaView 5.11's
                               route to a time series)

    Writes are atomic: a time is written into a hidden <case>/.<time>.tmp<pid>/
    directory, checked complete (the .hdf reads back, the .vtp has its size), the
    new indices into temporaries, then the directory renamed to <case>/<time>/ and
    the indices over the old ones: an index never lists a time that is not there.
    A run killed during a write leaves the previous times intact (and the hidden
    files, which the next run removes, rebuilding the indices). fsync only with
    SPH4FOAM_FSYNC=1 (durability against power loss, not needed against a kill).

    Point arrays: id (int64), kind, phase, patch (int32), U, acceleration (3 x double),
    rho, p, mass, volume, drho (double). FieldData: time, timeIndex. Group /sph4foam
    carries attributes: phases, patches (names), dimension, dx, evaluated (1 if the
    accelerations are those of the integrator, 0 for a set-up state), time, timeIndex
    and nextId (the next unique particle id: ids are never reused, also after the
    particle with the largest id is deleted; files without it: 1 + the largest id)
    and boundaryState (doubles the open boundaries carry across a restart); a
    processor file of a decomposed case also processor, nProcessors, subdomain and
    nTotal (the particles of all processors). The .vtp has the same point arrays,
    and FieldData TimeValue (VTK readers' time), time, timeIndex and phases (the
    phase names: VTKHDF readers take no strings, so the .hdf has them as the
    /sph4foam attribute phases).

    Write errors (a full disk, a read-only file system) on any rank of a write are
    a FOAM FATAL error naming the file and the cause, on every rank together; the
    time is then not committed and its hidden directory removed.
\*---------------------------------------------------------------------------*/
#pragma once

#include "particleFields.H"
#include "primitives.H"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace sph
{

struct particleFileMeta
{
    scalar time = 0;
    label timeIndex = 0;
    int dimension = 3;
    scalar dx = 0;
    bool evaluated = false;
    std::vector<std::string> phases, patches;
    //- The next unique particle id to hand out (ids are never reused, also across
    //  deletion and restart): written as /sph4foam attribute nextId; -1 when not
    //  known, then 1 + the largest id written (and, on reading a file without the
    //  attribute, 1 + the largest id read)
    label nextId = -1;
    //- State of the open boundaries that a restart needs (the relaxed reference
    //  velocity of each characteristic outlet): /sph4foam attribute boundaryState
    std::vector<double> boundaryState;
    //- A decomposed case's processor file (sphDecomposePar): this file's processor,
    //  their number, and its subdomain box (min x y z, max x y z); processor -1:
    //  a whole case. /sph4foam attributes processor, nProcessors, subdomain
    int processor = -1, nProcessors = 0;
    std::vector<double> subdomain;
    //- A processor file's whole case: the particles of all processors together
    //  (/sph4foam attribute nTotal, -1: not known), for sphReconstructPar's check
    label nTotal = -1;
};

//- Write particles [0, nOwned) to <dir>/particles.hdf (and .vtp if asked).
//  collective: every rank of a parallel run calls it with its own particles, and
//  together they write one file of each kind, the ranks' particles in rank order
//  (parallel HDF5 and MPI-IO; the same layout as a serial file)
void writeParticleFiles(const std::filesystem::path& dir, particleFields& P,
                        const particleFileMeta& meta, bool vtkhdf, bool vtp, bool collective = false);

//- Read <file> (particles.hdf); fills every state field and the metadata. With
//  nParts > 1: only part 'part' of nParts contiguous row ranges (a parallel
//  start: each rank reads a slice, then the particles go to their owners);
//  nextId falls back to the slice's largest id when the file has none
void readParticleFile(const std::filesystem::path& file, particleFields& P, particleFileMeta& meta,
                      std::size_t part = 0, std::size_t nParts = 1);

//- Atomically write the time directory <case>/<timeName>/ and the indices listing
//  it (collective: by all ranks together, the master creating and renaming the
//  hidden directory; a collective write first checks the free space, since
//  parallel HDF5 cannot fail on some ranks only). A failure of any step on any
//  rank: the hidden files removed, nothing renamed, FOAM FATAL on every rank
//  naming the file and the cause
void writeTimeDirectory(const std::filesystem::path& caseDir, const std::string& timeName,
                        particleFields& P, const particleFileMeta& meta, bool vtkhdf, bool vtp,
                        bool collective = false);

//- Complete written times of a case (directories named by a number holding
//  particles.hdf), sorted by time
std::vector<std::pair<scalar, std::string>> listTimes(const std::filesystem::path& caseDir);

//- Rewrite particles.hdf.series and particles.pvd from the written times
void writeSeriesIndices(const std::filesystem::path& caseDir);

//- Remove written times: the indices are rewritten without them first
void removeTimes(const std::filesystem::path& caseDir, const std::vector<std::string>& names);

//- Remove leftovers of an interrupted write (hidden .*.tmp* directories and index
//  temporaries; the indices are then rebuilt); the number removed or restored
int removeIncompleteWrites(const std::filesystem::path& caseDir);

//- Write text to a file atomically (temporary + rename)
void writeFileAtomic(const std::filesystem::path& file, const std::string& text);

} // namespace sph
