/*---------------------------------------------------------------------------*\
  sph4foam: volume fields written as OpenFOAM reads them.

Description
    A volScalarField or volVectorField of a polyMesh, written to
        <meshCase>/<time>/<name>
    in ASCII, as OpenFOAM v1912 writes one:
        FoamFile { version 2.0; format ascii; class volScalarField;
                   location "<time>"; object <name>; }
        dimensions      [0 0 0 0 0 0 0];
        internalField   nonuniform List<scalar> N ( ... );
        boundaryField   { <patch> { type ...; } ... }
    Values carry 17 significant digits (they read back to the same double).
    One boundaryField entry per patch of the mesh's boundary file, of a type
    OpenFOAM accepts for that patch type:
        patch, wall, mappedPatch, mappedWall         zeroGradient
        empty, wedge, symmetryPlane, symmetry,
        cyclic, cyclicAMI, cyclicACMI, cyclicSlip,
        nonuniformTransformCyclic                    the constraint type itself
        processor, processorCyclic                   the type, with 'value uniform 0' (or (0 0 0))
    (a constraint patch must carry its own type, and a processor patch a
    value); any other patch type is a FOAM FATAL naming the boundary file.

    A file is written to a hidden temporary in the same directory and renamed
    over the target, so a reader sees the old file or the new one, never half.
    A target that exists with another class (a volVectorField where a
    volScalarField is written, a uniformDimensionedField ...) is a FOAM FATAL
    naming it: checkTarget lets a writer check every target of a time before
    writing the first.

Usage
    const sph::foam::polyMesh mesh(meshCase);
    sph::foam::checkTarget(meshCase/"0.1"/"alpha.water", "volScalarField");
    sph::foam::writeVolField(meshCase, "0.1", "alpha.water", mesh, alpha, sph::foam::dimless);
    sph::foam::writeVolField(meshCase, "0.1", "U.water", mesh, U, sph::foam::dimVelocity);
\*---------------------------------------------------------------------------*/
#pragma once

#include "polyMesh.H"

#include <filesystem>
#include <string>
#include <vector>

namespace sph
{
namespace foam
{

//- OpenFOAM's dimension sets of the fields written here
inline const char* const dimless = "[0 0 0 0 0 0 0]";
inline const char* const dimVelocity = "[0 1 -1 0 0 0 0]";

//- The class in the FoamFile header of an existing file ("" if there is no file
//  or no header class)
std::string fileClass(const std::filesystem::path& file);

//- Fatal (naming the file) if it exists with a class other than className
void checkTarget(const std::filesystem::path& file, const std::string& className);

//- The boundaryField entry of a patch, zero the field's zero ("0", "(0 0 0)")
//  where a value is needed (fatal for a patch type not listed above)
std::string patchFieldEntry(const polyMesh& mesh, const polyPatch& patch, const std::string& zero);

//- Write <caseDir>/<time>/<name> atomically (the directory is created)
void writeVolField(const std::filesystem::path& caseDir, const std::string& time, const std::string& name,
                   const polyMesh& mesh, const std::vector<scalar>& values, const std::string& dimensions);
void writeVolField(const std::filesystem::path& caseDir, const std::string& time, const std::string& name,
                   const polyMesh& mesh, const std::vector<Vec3>& values, const std::string& dimensions);

} // namespace foam
} // namespace sph
