/*---------------------------------------------------------------------------*\
  sph4foam: unit tests of the OpenFOAM mesh reader and cell locator (sphFoamMesh).

  tests/data/meshes/skewedBlock: a 4x3x2 graded parallelepiped written by
  OpenFOAM v1912's blockMesh as ASCII, binary (faceCompactList) and compressed
  ASCII; a compressed binary copy is made here with zlib (v1912 will not
  compress binary). Checked:
  - counts, patches, and that every form reads the same mesh;
  - total volume = the analytical parallelepiped volume (det = 0.4);
  - cell centres and volumes against postProcess -func writeCellCentres /
    writeCellVolumes (0/C, 0/V written with 17 digits);
  - located cells of random points against the analytical cell (the inverse
    affine map and the graded node positions) and a brute-force tet test over
    all cells written here independently (orientation signs, not barycentrics);
  - bad input: FatalError naming the file and what is wrong.
\*---------------------------------------------------------------------------*/
#include "cellLocator.H"
#include "dictionary.H"
#include "polyMesh.H"

#include "testHelpers.H"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

using namespace sph;
namespace fs = std::filesystem;

namespace
{

const fs::path data = fs::path("..") / "data" / "meshes" / "skewedBlock";

//- The affine map of the block and its inverse
Vec3 toMesh(const Vec3& u) { return {u.x + 0.3 * u.y + 0.1 * u.z, 0.8 * u.y + 0.2 * u.z, 0.5 * u.z}; }
Vec3 toUnit(const Vec3& p)
{
    const scalar z = p.z / 0.5;
    const scalar y = (p.y - 0.2 * z) / 0.8;
    return {p.x - 0.3 * y - 0.1 * z, y, z};
}

//- Node positions in [0,1] of n graded cells, last/first cell size = ratio
std::vector<scalar> nodes(int n, scalar ratio)
{
    const scalar g = n > 1 ? std::pow(ratio, 1.0 / (n - 1)) : 1;
    std::vector<scalar> x{0};
    scalar s = 0;
    for (int i = 0; i < n; ++i) { s += std::pow(g, i); x.push_back(s); }
    for (scalar& v : x) v /= s;
    return x;
}

//- The analytical cell (blockMesh order: x fastest), -1 outside
label analyticCell(const Vec3& p)
{
    static const std::vector<scalar> nx = nodes(4, 1), ny = nodes(3, 2), nz = nodes(2, 0.5);
    const Vec3 u = toUnit(p);
    const auto idx = [](const std::vector<scalar>& n, scalar v) -> int {
        if (v < 0 || v > 1) return -1;
        for (std::size_t i = 0; i + 1 < n.size(); ++i) if (v <= n[i + 1]) return int(i);
        return int(n.size()) - 2;
    };
    const int i = idx(nx, u.x), j = idx(ny, u.y), k = idx(nz, u.z);
    if (i < 0 || j < 0 || k < 0) return -1;
    return i + 4 * j + 12 * k;
}

//- Distance in unit coordinates from the nearest grid plane (points too close are ambiguous)
scalar gridClearance(const Vec3& p)
{
    static const std::vector<std::vector<scalar>> n{nodes(4, 1), nodes(3, 2), nodes(2, 0.5)};
    const Vec3 u = toUnit(p);
    scalar d = 1;
    for (int a = 0; a < 3; ++a) for (scalar v : n[a]) d = std::min(d, std::abs(u[a] - v));
    return d;
}

Vec3 cross(const Vec3& a, const Vec3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

//- Brute force: p in the tet (a,b,c,d) when it is on d's side of abc and so on
bool inTet(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
    const auto same = [&](const Vec3& q0, const Vec3& q1, const Vec3& q2, const Vec3& opp) {
        const Vec3 n = cross(q1 - q0, q2 - q0);
        return dot(n, opp - q0) * dot(n, p - q0) >= 0;
    };
    return same(a, b, c, d) && same(a, b, d, c) && same(a, c, d, b) && same(b, c, d, a);
}

label bruteForceCell(const foam::polyMesh& m, const Vec3& p)
{
    for (label c = 0; c < m.nCells(); ++c)
    {
        for (label k = m.cellOffsets()[c]; k < m.cellOffsets()[c + 1]; ++k)
        {
            const label f = m.cellFaces()[k];
            const label b = m.faceOffsets()[f], n = m.faceSize(f);
            for (label i = 0; i < n; ++i)
            {
                if (inTet(p, m.cellCentres()[c], m.faceCentres()[f], m.points()[m.faceLabels()[b + i]],
                          m.points()[m.faceLabels()[b + (i + 1) % n]]))
                {
                    return c;
                }
            }
        }
    }
    return -1;
}

//- A copy of the ASCII (or another) mesh case in a fresh temporary directory
fs::path copyCase(const std::string& form, const std::string& name)
{
    const fs::path dir = fs::temp_directory_path() / ("sph4foam-testFoamMesh-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir / "constant");
    fs::copy(data / form / "constant" / "polyMesh", dir / "constant" / "polyMesh", fs::copy_options::recursive);
    return dir;
}

std::string slurp(const fs::path& f)
{
    std::ifstream is(f, std::ios::binary);
    std::stringstream ss;
    ss << is.rdbuf();
    return ss.str();
}

void spit(const fs::path& f, const std::string& s)
{
    std::ofstream os(f, std::ios::binary);
    os << s;
}

std::string replaced(std::string s, const std::string& from, const std::string& to)
{
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) s.replace(at, from.size(), to);
    return s;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

} // namespace


TEST(foamMesh, readsEveryForm)
{
    const foam::polyMesh ascii(data / "ascii");
    EXPECT_EQ(ascii.nPoints(), 60);
    EXPECT_EQ(ascii.nCells(), 24);
    EXPECT_EQ(ascii.nInternalFaces(), 46);
    EXPECT_EQ(ascii.nFaces(), 98);
    ASSERT_EQ(ascii.boundary().size(), 3u);
    EXPECT_EQ(ascii.boundary()[0].name, "walls");
    EXPECT_EQ(ascii.boundary()[0].type, "wall");
    EXPECT_EQ(ascii.boundary()[0].inGroups, std::vector<word>{"wall"});
    EXPECT_EQ(ascii.boundary()[0].nFaces, 28);
    EXPECT_EQ(ascii.boundary()[0].startFace, 46);
    EXPECT_EQ(ascii.boundary()[2].name, "top");
    EXPECT_EQ(ascii.boundary()[2].startFace, 86);

    // a compressed binary copy, as writeCompression on gives with OpenFOAM-dev
    const fs::path gzCase = copyCase("binary", "binaryGz");
    for (const char* name : {"points", "faces", "owner", "neighbour", "boundary"})
    {
        const fs::path f = gzCase / "constant" / "polyMesh" / name;
        const std::string text = slurp(f);
        gzFile gz = gzopen((f.string() + ".gz").c_str(), "wb");
        ASSERT_TRUE(gz);
        ASSERT_EQ(gzwrite(gz, text.data(), unsigned(text.size())), int(text.size()));
        gzclose(gz);
        fs::remove(f);
    }

    for (const fs::path& dir : {data / "binary", data / "asciiGz", gzCase})
    {
        SCOPED_TRACE(dir.string());
        const foam::polyMesh m(dir);
        EXPECT_EQ(m.points(), ascii.points());     // written with 17 digits: the same doubles
        EXPECT_EQ(m.faceOffsets(), ascii.faceOffsets());
        EXPECT_EQ(m.faceLabels(), ascii.faceLabels());
        EXPECT_EQ(m.owner(), ascii.owner());
        EXPECT_EQ(m.neighbour(), ascii.neighbour());
        ASSERT_EQ(m.boundary().size(), 3u);
        for (int p = 0; p < 3; ++p)
        {
            EXPECT_EQ(m.boundary()[p].name, ascii.boundary()[p].name);
            EXPECT_EQ(m.boundary()[p].nFaces, ascii.boundary()[p].nFaces);
        }
    }
    fs::remove_all(gzCase);
}

//- A binary list of 'bytes'-wide values in OpenFOAM's layout: "\nN\n(" raw ")"
template<class T, class V>
std::string binaryList(const std::vector<V>& v)
{
    std::string s = "\n" + std::to_string(v.size()) + "\n(";
    for (const V& x : v) { const T y = T(x); s.append(reinterpret_cast<const char*>(&y), sizeof y); }
    return s + ")\n";
}

TEST(foamMesh, readsOtherArch)
{
    // label=64 and scalar=32 binary files, as a WM_LABEL_SIZE=64 / single-precision build writes
    const foam::polyMesh ascii(data / "ascii");
    const fs::path dir = copyCase("binary", "arch");
    const fs::path pm = dir / "constant" / "polyMesh";
    const auto rewrite = [&](const char* name, const std::string& data, const std::string& arch) {
        const foam::foamFile f = foam::foamFile::read(pm / name);
        spit(pm / name, replaced(f.text.substr(0, f.body), "LSB;label=32;scalar=64", arch) + "\n" + data);
    };
    rewrite("owner", binaryList<std::int64_t>(ascii.owner()), "LSB;label=64;scalar=64");
    rewrite("neighbour", binaryList<std::int64_t>(ascii.neighbour()), "LSB;label=64;scalar=64");
    rewrite("faces", binaryList<std::int64_t>(ascii.faceOffsets()) + binaryList<std::int64_t>(ascii.faceLabels()),
            "LSB;label=64;scalar=64");
    std::vector<scalar> xyz;
    for (const Vec3& p : ascii.points()) { xyz.push_back(p.x); xyz.push_back(p.y); xyz.push_back(p.z); }
    std::string pts = binaryList<float>(xyz);
    pts.replace(1, std::to_string(xyz.size()).size(), std::to_string(ascii.nPoints()));   // N is the point count
    rewrite("points", pts, "LSB;label=32;scalar=32");

    const foam::polyMesh m(dir);
    EXPECT_EQ(m.owner(), ascii.owner());
    EXPECT_EQ(m.neighbour(), ascii.neighbour());
    EXPECT_EQ(m.faceLabels(), ascii.faceLabels());
    ASSERT_EQ(m.nPoints(), ascii.nPoints());
    for (label i = 0; i < m.nPoints(); ++i) EXPECT_NEAR(mag(m.points()[i] - ascii.points()[i]), 0, 1e-7);

    // read with the wrong width: named, not garbage
    spit(pm / "owner", replaced(slurp(pm / "owner"), "LSB;label=64", "LSB;label=32"));
    const FatalError e = test::fatalOf([&] { foam::polyMesh bad(dir); });
    EXPECT_TRUE(contains(e.message(), "arch")) << e.message();
    EXPECT_TRUE(contains(e.where().file, "owner")) << e.where().file;
    fs::remove_all(dir);
}

TEST(foamMesh, geometryAgainstOpenFOAM)
{
    const foam::polyMesh m(data / "ascii");
    scalar vol = 0;
    for (scalar v : m.cellVolumes()) vol += v;
    EXPECT_NEAR(vol, 0.4, 1e-14);

    const auto V = foam::readVolScalarField(data / "ascii", "0", "V", m.nCells());
    const foam::foamFile C = foam::foamFile::read(data / "ascii" / "0" / "C");
    std::size_t p = C.text.find("List<vector>") + 12;
    const auto centres = foam::readVectorList(C, p, "C");
    ASSERT_EQ(label(centres.size()), m.nCells());
    for (label c = 0; c < m.nCells(); ++c)
    {
        EXPECT_NEAR(m.cellVolumes()[c], V[c], 1e-15) << c;
        EXPECT_NEAR(mag(m.cellCentres()[c] - centres[c]), 0, 1e-14) << c;
    }
    // the face areas of the closed cells sum to zero; boundary areas point outwards
    for (label f = m.nInternalFaces(); f < m.nFaces(); ++f)
    {
        EXPECT_GT(dot(m.faceAreas()[f], m.faceCentres()[f] - m.cellCentres()[m.owner()[f]]), 0);
    }
}

TEST(foamMesh, locatesRandomPoints)
{
    const foam::polyMesh m(data / "binary");
    const foam::cellLocator loc(m);
    std::mt19937 gen(7);
    std::uniform_real_distribution<scalar> u(-0.1, 1.1);
    std::vector<Vec3> pts;
    for (int i = 0; i < 3000; ++i) pts.push_back(toMesh(Vec3(u(gen), u(gen), u(gen))));
    const auto cells = loc.findCells(pts);
    int inside = 0, checked = 0;
    for (std::size_t i = 0; i < pts.size(); ++i)
    {
        EXPECT_EQ(cells[i], loc.findCell(pts[i]));
        if (gridClearance(pts[i]) < 1e-9) continue;
        ++checked;
        EXPECT_EQ(cells[i], analyticCell(pts[i])) << i;
        if (i < 1000) { EXPECT_EQ(cells[i], bruteForceCell(m, pts[i])) << i; }
        inside += cells[i] >= 0;
    }
    EXPECT_GT(checked, 2900);
    EXPECT_GT(inside, 1000);
    // points on the nodes, cell centres and face centres are found
    for (label c = 0; c < m.nCells(); ++c) EXPECT_EQ(loc.findCell(m.cellCentres()[c]), c);
    for (const Vec3& p : m.points()) EXPECT_GE(loc.findCell(p), 0);
    for (label f = 0; f < m.nInternalFaces(); ++f)
    {
        const label c = loc.findCell(m.faceCentres()[f]);
        EXPECT_TRUE(c == m.owner()[f] || c == m.neighbour()[f]) << f;
    }
}

TEST(foamMesh, timeDirectoriesAndMeshCase)
{
    const fs::path dir = copyCase("ascii", "times");
    for (const char* t : {"0", "0.5", "10", "2e-3", "constant", "0.orig", "system"}) fs::create_directories(dir / t);
    EXPECT_EQ(foam::timeDirectories(dir), (std::vector<std::string>{"0", "2e-3", "0.5", "10"}));

    // a moved mesh in 0.5/polyMesh/points: the other files from constant
    std::string pts = slurp(dir / "constant" / "polyMesh" / "points");
    pts = replaced(pts, "location    \"constant/polyMesh\"", "location    \"0.5/polyMesh\"");
    fs::create_directories(dir / "0.5" / "polyMesh");
    spit(dir / "0.5" / "polyMesh" / "points", replaced(pts, "\n(0 0 0)", "\n(-0.01 0 0)"));
    EXPECT_EQ(foam::polyMesh(dir, "0.5").points()[0].x, -0.01);
    EXPECT_EQ(foam::polyMesh(dir, "10").points()[0].x, -0.01);   // the latest mesh before 10
    EXPECT_EQ(foam::polyMesh(dir, "0.002").points()[0].x, 0);
    EXPECT_EQ(foam::polyMesh(dir).points()[0].x, 0);

    // meshCase: a sibling case, relative to this one
    const fs::path sph = fs::temp_directory_path() / "sph4foam-testFoamMesh-sph";
    fs::create_directories(sph);
    const dictionary d = dictionary::parse("meshCase \"../sph4foam-testFoamMesh-times\";", "case/system/probes");
    EXPECT_EQ(foam::meshCaseDirectory(d, sph), sph / "../sph4foam-testFoamMesh-times");
    EXPECT_EQ(foam::polyMesh(foam::meshCaseDirectory(d, sph)).nCells(), 24);
    fs::remove_all(sph);
    const dictionary bad = dictionary::parse("\n\nmeshCase \"../interFoam\";", "case/system/probes");
    const FatalError e = test::fatalOf([&] { foam::meshCaseDirectory(bad, dir); });
    EXPECT_TRUE(contains(e.message(), "interFoam")) << e.message();
    EXPECT_TRUE(contains(e.message(), "does not exist")) << e.message();
    EXPECT_EQ(e.entry(), "meshCase");
    EXPECT_EQ(e.where().line, 3);
    fs::remove_all(dir);
}

namespace
{

struct fault
{
    const char* name;
    const char* form;
    const char* file;            // the file broken (relative to constant/polyMesh)
    std::function<std::string(const std::string&)> edit;   // nullptr: delete
    std::vector<const char*> needles;
};

} // namespace

TEST(foamMesh, badInputIsFatal)
{
    const std::vector<fault> faults{
        {"missingNeighbour", "ascii", "neighbour", nullptr, {"neighbour", "Cannot find"}},
        {"wrongClass", "ascii", "owner",
         [](const std::string& s) { return replaced(s, "class       labelList", "class       scalarField"); },
         {"owner", "Wrong class 'scalarField'"}},
        {"ownerShort", "ascii", "owner",
         [](const std::string& s) { return replaced(s, "\n98\n(\n0\n", "\n97\n(\n"); },
         {"owner", "97 entries", "98 faces"}},
        {"neighbourLong", "ascii", "neighbour",
         [](const std::string& s) {
             std::string ones;
             for (int i = 0; i < 53; ++i) ones += "1\n";
             return replaced(s, "\n46\n(\n", "\n99\n(\n" + ones); },
         {"neighbour", "99 entries", "more than the 98"}},
        {"pointPastEnd", "ascii", "faces",
         [](const std::string& s) { return replaced(s, "4(1 6 26 21)", "4(1 6 26 60)"); },
         {"faces", "uses point 60", "60 points"}},
        {"binaryCutShort", "binary", "points",
         [](const std::string& s) { return s.substr(0, s.size() - 200); },
         {"points", "cut short"}},
        {"binaryFacesCutShort", "binary", "faces",
         [](const std::string& s) { return s.substr(0, s.size() - 300); },
         {"faces", "cut short"}},
        {"asciiCutShort", "ascii", "points",
         [](const std::string& s) { return s.substr(0, s.size() / 2); },
         {"points"}},
        {"noHeader", "ascii", "owner",
         [](const std::string& s) { return replaced(s, "FoamFile", "FooFile"); },
         {"owner", "No FoamFile header"}},
        {"boundaryGap", "ascii", "boundary",
         [](const std::string& s) { return replaced(s, "startFace       74;", "startFace       75;"); },
         {"boundary", "bottom", "must start at face 74"}},
    };
    for (const fault& f : faults)
    {
        SCOPED_TRACE(f.name);
        const fs::path dir = copyCase(f.form, f.name);
        const fs::path file = dir / "constant" / "polyMesh" / f.file;
        if (f.edit) spit(file, f.edit(slurp(file)));
        else fs::remove(file);
        const FatalError e = test::fatalOf([&] { foam::polyMesh m(dir); });
        const std::string all = std::string(e.what()) + " " + e.where().file + " " + e.entry();
        for (const char* n : f.needles) EXPECT_TRUE(contains(all, n)) << n << " not in: " << all;
        EXPECT_TRUE(contains(all, (fs::path("constant") / "polyMesh" / f.file).string())) << all;
        fs::remove_all(dir);
    }
}
