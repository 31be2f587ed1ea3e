/*---------------------------------------------------------------------------*\
  sph4foam: an OpenFOAM polyMesh read from a case (constant/polyMesh or a
  time directory's polyMesh), with its face and cell geometry.

Description
    Reads the five files OpenFOAM's polyMesh is made of:
        points      vectorField
        faces       faceList (ASCII "N(4(a b c d) ...)") or faceCompactList
                    (two labelLists: N+1 offsets, then the flat point labels;
                    what OpenFOAM writes in binary)
        owner       labelList, one per face
        neighbour   labelList, one per internal face
        boundary    polyBoundaryMesh: "N( name { type; inGroups; nFaces; startFace; } ...)"
    in ASCII or binary ("format binary;" in the FoamFile header; label and
    scalar width from "arch "LSB;label=32;scalar=64";", OpenFOAM's defaults
    when absent), each plain or gzip-compressed ("points.gz": OpenFOAM's
    writeCompression on). The header and the boundary file go through the
    project's dictionary reader; the big lists through a dedicated reader.

    For a time, each file comes from the latest time directory not after it
    whose polyMesh holds it ("<case>/0.5/polyMesh/points", as a moving-mesh or
    snappyHexMesh case writes), else from constant/polyMesh (OpenFOAM's
    findInstance).

    Derived as OpenFOAM's primitiveMesh does (so values agree with
    postProcess -func writeCellCentres / writeCellVolumes):
        face centres and area vectors: triangles around the mean of the face
        points; cell centres and volumes: pyramids from each face to the mean
        of the cell's face centres.

    Every inconsistency is a FOAM FATAL (IO) error naming the file and what is
    wrong: a missing file, a wrong class, a binary list cut short, an owner
    list not as long as the faces, a neighbour list longer than the owner one,
    a face that uses a point past the points, a cell index past the cells, a
    boundary that does not cover the boundary faces.

Usage
    // a function object's dictionary may name another case holding the mesh:
    //     meshCase    "../interFoam";   // optional, relative to this case
    const auto dir = sph::foam::meshCaseDirectory(dict, caseDir);
    const sph::foam::polyMesh mesh(dir);            // or polyMesh(dir, "0.5")
    mesh.nCells(); mesh.cellCentres(); mesh.cellVolumes();
\*---------------------------------------------------------------------------*/
#pragma once

#include "dictionary.H"
#include "primitives.H"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sph
{
namespace foam
{

//- One boundary patch of the boundary file
struct polyPatch
{
    word name;
    word type;
    std::vector<word> inGroups;
    label nFaces = 0;
    label startFace = 0;
    dictionary dict;             // every entry as written (neighbourPatch, transform, ...)
};

//- The text of an OpenFOAM file (decompressed if "<file>.gz" is the one
//  present) with its FoamFile header; 'body' is where the data after the
//  header starts
struct foamFile
{
    std::filesystem::path path;          // the file actually read (may end in .gz)
    std::string text;
    dictionary header;
    word format = "ascii";               // ascii | binary
    word className;
    int labelBytes = 4;                  // from arch, OpenFOAM's default label=32
    int scalarBytes = 8;                 // from arch, scalar=64
    std::size_t body = 0;

    //- Read 'file' or 'file.gz'; fatal if neither exists or there is no header
    static foamFile read(const std::filesystem::path& file);

    //- Fatal unless the header's class is one of 'classes'
    void checkClass(const std::vector<word>& classes) const;
};

//- Read a list in the file's format from 'pos' on (advanced past it): a
//  labelList, a scalarList, a vectorField ("N(...)", binary "N(bytes)",
//  uniform "N{v}"). 'what' names the list in messages.
std::vector<label> readLabelList(const foamFile& f, std::size_t& pos, const std::string& what);
std::vector<scalar> readScalarList(const foamFile& f, std::size_t& pos, const std::string& what);
std::vector<Vec3> readVectorList(const foamFile& f, std::size_t& pos, const std::string& what);

//- The directory of the case holding the mesh: '<caseDir>/<meshCase>' when the
//  dictionary has a meshCase entry (relative to caseDir unless absolute), else
//  caseDir. Fatal (IO) at the entry if that directory or its
//  constant/polyMesh does not exist.
std::filesystem::path meshCaseDirectory(const dictionary& dict, const std::filesystem::path& caseDir);

//- The time directories of a case (names that are numbers, as OpenFOAM's
//  Time::findTimes), sorted by value; "constant" and "0.orig" are not times
std::vector<std::string> timeDirectories(const std::filesystem::path& caseDir);

//- The cell values of a volScalarField (e.g. alpha.water) in
//  '<caseDir>/<time>/<name>': internalField uniform or nonuniform List<scalar>,
//  ASCII or binary, compressed or not. Fatal if missing or not nCells long.
std::vector<scalar> readVolScalarField(const std::filesystem::path& caseDir,
                                       const std::string& time, const std::string& name,
                                       label nCells);

class polyMesh
{
public:
    //- Read from '<caseDir>/constant/polyMesh', or, for a time, per file from
    //  the latest '<caseDir>/<t>/polyMesh' with t <= time that holds it
    explicit polyMesh(const std::filesystem::path& caseDir, const std::string& time = "");

    label nPoints() const { return label(points_.size()); }
    label nFaces() const { return label(owner_.size()); }
    label nInternalFaces() const { return label(neighbour_.size()); }
    label nCells() const { return nCells_; }

    const std::vector<Vec3>& points() const { return points_; }
    //- Face f's point labels: faceLabels()[faceOffsets()[f] .. faceOffsets()[f+1])
    const std::vector<label>& faceOffsets() const { return faceOffsets_; }
    const std::vector<label>& faceLabels() const { return faceLabels_; }
    label faceSize(label f) const { return faceOffsets_[f + 1] - faceOffsets_[f]; }
    const std::vector<label>& owner() const { return owner_; }
    const std::vector<label>& neighbour() const { return neighbour_; }
    const std::vector<polyPatch>& boundary() const { return boundary_; }

    //- Cell c's faces: cellFaces()[cellOffsets()[c] .. cellOffsets()[c+1])
    const std::vector<label>& cellOffsets() const { return cellOffsets_; }
    const std::vector<label>& cellFaces() const { return cellFaces_; }

    const std::vector<Vec3>& faceCentres() const { return faceCentres_; }
    const std::vector<Vec3>& faceAreas() const { return faceAreas_; }
    const std::vector<Vec3>& cellCentres() const { return cellCentres_; }
    const std::vector<scalar>& cellVolumes() const { return cellVolumes_; }

    //- Where each file was read from (messages, tests)
    const std::filesystem::path& meshDir() const { return meshDir_; }

private:
    //- Cell labels valid; builds the cell -> faces lists
    void check(const std::filesystem::path& ownerFile, const std::filesystem::path& neighbourFile);
    void calcGeometry();

    std::filesystem::path meshDir_;
    std::vector<Vec3> points_;
    std::vector<label> faceOffsets_, faceLabels_;
    std::vector<label> owner_, neighbour_;
    std::vector<polyPatch> boundary_;
    label nCells_ = 0;
    std::vector<label> cellOffsets_, cellFaces_;
    std::vector<Vec3> faceCentres_, faceAreas_, cellCentres_;
    std::vector<scalar> cellVolumes_;
};

} // namespace foam
} // namespace sph
