/*---------------------------------------------------------------------------*\
  sph4foam: reading an OpenFOAM polyMesh (see polyMesh.H); the file and list
  parsing it uses is in foamFile.C
\*---------------------------------------------------------------------------*/
#include "foamFileParse.H"

#include "error.H"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>

namespace fs = std::filesystem;

namespace sph
{
namespace foam
{

using namespace parse;


// * * * * * * * * * * * * * * * * polyMesh  * * * * * * * * * * * * * * * //

polyMesh::polyMesh(const fs::path& caseDir, const std::string& time)
{
    std::error_code ec;
    if (!fs::is_directory(caseDir, ec))
    {
        fatalError(msg() << "The case directory " << caseDir.string() << " does not exist.", fn);
    }
    meshDir_ = caseDir / "constant" / "polyMesh";
    // as OpenFOAM's findInstance: the latest time not after 'time' whose
    // polyMesh holds the file, else constant
    std::vector<std::pair<scalar, std::string>> times;
    if (!time.empty())
    {
        scalar t = 0;
        const auto r = std::from_chars(time.data(), time.data() + time.size(), t);
        if (r.ec != std::errc() || r.ptr != time.data() + time.size())
        {
            fatalError(msg() << "'" << time << "' is not a time (of " << caseDir.string() << ").", fn);
        }
        for (const std::string& name : timeDirectories(caseDir))
        {
            scalar tn = 0;
            std::from_chars(name.data(), name.data() + name.size(), tn);
            if (tn <= t * (1 + 1e-12) + 1e-300) times.emplace_back(tn, name);
        }
    }
    const auto where = [&](const char* name) {
        for (auto it = times.rbegin(); it != times.rend(); ++it)
        {
            const fs::path t = caseDir / it->second / "polyMesh" / name;
            fs::path gz = t;
            gz += ".gz";
            if (fs::is_regular_file(t, ec) || fs::is_regular_file(gz, ec)) return t;
        }
        return meshDir_ / name;
    };

    fs::path facesPath, ownerPath, neighbourPath;
    {
        const foamFile f = foamFile::read(where("points"));
        f.checkClass({"vectorField"});
        std::size_t p = f.body;
        points_ = readVectorList(f, p, "points");
        expectEnd(f, p, "points");
    }
    {
        const foamFile f = foamFile::read(where("faces"));
        facesPath = f.path;
        f.checkClass({"faceList", "faceCompactList"});
        std::size_t p = f.body;
        if (f.className == "faceCompactList")
        {
            faceOffsets_ = readLabelList(f, p, "faces offsets");
            faceLabels_ = readLabelList(f, p, "faces point labels");
            if (faceOffsets_.empty()) faceOffsets_.push_back(0);
            bool ok = faceOffsets_.front() == 0 && faceOffsets_.back() == label(faceLabels_.size());
            for (std::size_t i = 1; ok && i < faceOffsets_.size(); ++i)
            {
                ok = faceOffsets_[i] > faceOffsets_[i - 1];
            }
            if (!ok)
            {
                fileFatal(f, f.body, "faces", msg() << "The face offsets of the faceCompactList are not "
                          "increasing from 0 to the number of point labels (" << faceLabels_.size()
                          << "). The file is damaged: write the mesh again.");
            }
        }
        else if (f.format == "binary")
        {
            fileFatal(f, p, "faces", "A binary faceList is not supported (OpenFOAM writes binary faces "
                      "as faceCompactList).");
        }
        else
        {
            label n = 0;
            const char open = listStart(f, p, "faces", n);
            if (open != '(')
            {
                fileFatal(f, p, "faces", "Expected '(' to start the list of faces.");
            }
            faceOffsets_.reserve(std::size_t(n) + 1);
            faceLabels_.reserve(4 * std::size_t(n));
            faceOffsets_.push_back(0);
            for (label i = 0; i < n; ++i)
            {
                const label m = parseLabel(f, p, "faces");
                if (m < 0)
                {
                    fileFatal(f, p, "faces", msg() << "Face " << i << " has a negative size " << m << ".");
                }
                expectChar(f, p, '(', "faces");
                for (label j = 0; j < m; ++j) faceLabels_.push_back(parseLabel(f, p, "faces"));
                expectChar(f, p, ')', "faces");
                faceOffsets_.push_back(label(faceLabels_.size()));
            }
            expectChar(f, p, ')', "faces");
        }
        expectEnd(f, p, "faces");
        const label np = nPoints();
        for (std::size_t i = 0; i + 1 < faceOffsets_.size(); ++i)
        {
            if (faceOffsets_[i + 1] - faceOffsets_[i] < 3)
            {
                fileFatal(f, f.body, "faces", msg() << "Face " << i << " has "
                          << faceOffsets_[i + 1] - faceOffsets_[i] << " points; a face needs at least 3.");
            }
        }
        for (std::size_t k = 0; k < faceLabels_.size(); ++k)
        {
            if (faceLabels_[k] < 0 || faceLabels_[k] >= np)
            {
                const auto face = std::upper_bound(faceOffsets_.begin(), faceOffsets_.end(), label(k))
                                - faceOffsets_.begin() - 1;
                fileFatal(f, f.body, "faces", msg() << "Face " << face << " uses point " << faceLabels_[k]
                          << ", but " << where("points").string() << " has " << np
                          << " points (0.." << np - 1 << "). The mesh files do not belong together.");
            }
        }
    }
    // owner and neighbour: a labelList file each; its foamFile stays for the messages
    const auto readLabelFile = [&](const char* name, fs::path& path, std::vector<label>& list)
    {
        foamFile f = foamFile::read(where(name));
        path = f.path;
        f.checkClass({"labelList"});
        std::size_t p = f.body;
        list = readLabelList(f, p, name);
        expectEnd(f, p, name);
        return f;
    };
    {
        const foamFile f = readLabelFile("owner", ownerPath, owner_);
        if (owner_.size() + 1 != faceOffsets_.size())
        {
            fileFatal(f, f.body, "owner", msg() << "The owner list has " << owner_.size() << " entries, but "
                      << facesPath.string() << " has " << faceOffsets_.size() - 1
                      << " faces: there is one owner cell per face. The mesh files do not belong together.");
        }
    }
    {
        const foamFile f = readLabelFile("neighbour", neighbourPath, neighbour_);
        if (neighbour_.size() > owner_.size())
        {
            fileFatal(f, f.body, "neighbour", msg() << "The neighbour list has " << neighbour_.size()
                      << " entries, more than the " << owner_.size() << " of " << ownerPath.string()
                      << ": there is one neighbour per internal face.");
        }
    }
    check(ownerPath, neighbourPath);

    {
        const foamFile f = foamFile::read(where("boundary"));
        f.checkClass({"polyBoundaryMesh"});
        // "N ( patch { ... } ... )": blank the count and the outer parentheses
        // (keeping the lines) so that the patches read as a dictionary
        std::string text = f.text;
        std::size_t p = f.body;
        label n = 0;
        if (listStart(f, p, "boundary", n) != '(')
        {
            fileFatal(f, p, "boundary", "Expected '(' to start the list of patches.");
        }
        for (std::size_t i = f.body; i < p; ++i) if (text[i] != '\n') text[i] = ' ';
        const std::size_t close = text.rfind(')');
        if (close == std::string::npos || close < p)
        {
            fileFatal(f, text.size(), "boundary", "The list of patches has no closing ')'.");
        }
        text[close] = ' ';
        const dictionary d = dictionary::parse(text, f.path.string());
        std::vector<word> names;
        for (const word& k : d.toc()) if (k != "FoamFile") names.push_back(k);
        if (label(names.size()) != n)
        {
            fileFatal(f, f.body, "boundary", msg() << "The boundary list says " << n << " patches but has "
                      << names.size() << ".");
        }
        label start = nInternalFaces();
        for (const word& name : names)
        {
            polyPatch pp;
            pp.name = name;
            pp.dict = d.subDict(name);
            pp.type = pp.dict.get<word>("type");
            pp.nFaces = pp.dict.get<label>("nFaces");
            pp.startFace = pp.dict.get<label>("startFace");
            pp.dict.readIfPresent("inGroups", pp.inGroups);
            if (pp.startFace != start || pp.nFaces < 0)
            {
                fatalIOError(msg() << "Patch " << name << " starts at face " << pp.startFace
                             << " with " << pp.nFaces << " faces; it must start at face " << start
                             << (boundary_.empty() ? std::string(", after the internal faces")
                                 : ", where patch " + boundary_.back().name + " ends")
                             << " (the patches follow the " << nInternalFaces()
                             << " internal faces in order, without gaps).",
                             pp.dict.location("startFace"), pp.dict.scopedKey("startFace"), {}, fn);
            }
            start += pp.nFaces;
            boundary_.push_back(std::move(pp));
        }
        if (start != nFaces())
        {
            fileFatal(f, f.body, "boundary", msg() << "The patches end at face " << start << " but the mesh has "
                      << nFaces() << " faces: the boundary does not belong to this mesh.");
        }
    }
    calcGeometry();
}

void polyMesh::check(const fs::path& ownerFile, const fs::path& neighbourFile)
{
    label maxCell = -1;
    for (std::size_t f = 0; f < owner_.size(); ++f)
    {
        if (owner_[f] < 0)
        {
            fatalIOError(msg() << "Face " << f << " has a negative owner cell " << owner_[f] << ".",
                         SourceLocation{ownerFile.string(), 0}, "", {}, fn);
        }
        maxCell = std::max(maxCell, owner_[f]);
    }
    for (std::size_t f = 0; f < neighbour_.size(); ++f)
    {
        if (neighbour_[f] < 0 || neighbour_[f] == owner_[f])
        {
            fatalIOError(msg() << "Internal face " << f << " has neighbour cell " << neighbour_[f]
                         << (neighbour_[f] < 0 ? " (negative)" : " (its own owner)") << ".",
                         SourceLocation{neighbourFile.string(), 0}, "", {}, fn);
        }
        maxCell = std::max(maxCell, neighbour_[f]);
    }
    nCells_ = maxCell + 1;

    // cell -> faces, in face order (as OpenFOAM's cells())
    cellOffsets_.assign(std::size_t(nCells_) + 1, 0);
    for (label c : owner_) ++cellOffsets_[std::size_t(c) + 1];
    for (label c : neighbour_) ++cellOffsets_[std::size_t(c) + 1];
    for (std::size_t c = 0; c < std::size_t(nCells_); ++c) cellOffsets_[c + 1] += cellOffsets_[c];
    cellFaces_.resize(std::size_t(cellOffsets_.back()));
    std::vector<label> fill(cellOffsets_.begin(), cellOffsets_.end() - 1);
    for (std::size_t f = 0; f < owner_.size(); ++f)
    {
        cellFaces_[std::size_t(fill[std::size_t(owner_[f])]++)] = label(f);
        if (f < neighbour_.size()) cellFaces_[std::size_t(fill[std::size_t(neighbour_[f])]++)] = label(f);
    }
    for (label c = 0; c < nCells_; ++c)
    {
        if (cellOffsets_[c + 1] - cellOffsets_[c] < 4)
        {
            fatalIOError(msg() << "Cell " << c << " has " << cellOffsets_[c + 1] - cellOffsets_[c]
                         << " faces; a cell needs at least 4. The owner and neighbour lists are damaged.",
                         SourceLocation{ownerFile.string(), 0}, "", {}, fn);
        }
    }
}

void polyMesh::calcGeometry()
{
    const label nf = nFaces();
    faceCentres_.resize(std::size_t(nf));
    faceAreas_.resize(std::size_t(nf));
    // as primitiveMesh::makeFaceCentresAndAreas: triangles around the point average
    #pragma omp parallel for schedule(static)
    for (label f = 0; f < nf; ++f)
    {
        const label* lab = faceLabels_.data() + faceOffsets_[f];
        const label n = faceOffsets_[f + 1] - faceOffsets_[f];
        const Vec3* P = points_.data();
        if (n == 3)
        {
            const Vec3 &a = P[lab[0]], &b = P[lab[1]], &c = P[lab[2]];
            faceCentres_[f] = (1.0 / 3.0) * (a + b + c);
            const Vec3 u = b - a, v = c - a;
            faceAreas_[f] = 0.5 * Vec3(u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x);
            continue;
        }
        Vec3 est;
        for (label i = 0; i < n; ++i) est += P[lab[i]];
        est = est / scalar(n);
        Vec3 sumN, sumAc;
        scalar sumA = 0;
        for (label i = 0; i < n; ++i)
        {
            const Vec3& a = P[lab[i]];
            const Vec3& b = P[lab[i + 1 == n ? 0 : i + 1]];
            const Vec3 u = b - a, v = est - a;
            const Vec3 nn(u.y * v.z - u.z * v.y, u.z * v.x - u.x * v.z, u.x * v.y - u.y * v.x);
            const scalar ar = mag(nn);
            sumN += nn;
            sumA += ar;
            sumAc += ar * (a + b + est);
        }
        if (sumA < 1e-150)
        {
            faceCentres_[f] = est;
            faceAreas_[f] = Vec3();
        }
        else
        {
            faceCentres_[f] = (1.0 / 3.0) * sumAc / sumA;
            faceAreas_[f] = 0.5 * sumN;
        }
    }

    // as primitiveMesh::makeCellCentresAndVols: pyramids to the face-centre average
    cellCentres_.resize(std::size_t(nCells_));
    cellVolumes_.resize(std::size_t(nCells_));
    #pragma omp parallel for schedule(static)
    for (label c = 0; c < nCells_; ++c)
    {
        const label b = cellOffsets_[c], e = cellOffsets_[c + 1];
        Vec3 est;
        for (label k = b; k < e; ++k) est += faceCentres_[cellFaces_[k]];
        est = est / scalar(e - b);
        Vec3 ctr;
        scalar vol = 0;
        for (label k = b; k < e; ++k)
        {
            const label f = cellFaces_[k];
            const scalar sign = owner_[f] == c ? 1.0 : -1.0;
            const scalar pyr3 = sign * dot(faceAreas_[f], faceCentres_[f] - est);
            ctr += pyr3 * (0.75 * faceCentres_[f] + 0.25 * est);
            vol += pyr3;
        }
        cellCentres_[c] = std::abs(vol) > 1e-150 ? ctr / vol : est;
        cellVolumes_[c] = vol / 3.0;
    }
}

} // namespace foam
} // namespace sph
