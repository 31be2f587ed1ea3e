// foamFields: volume fields written as OpenFOAM reads them (src/sph/foam/foamFields.H), read back
// by the project's own OpenFOAM field reader (polyMesh.H's readVolScalarField), on the skewed
// block test mesh (tests/data/meshes/skewedBlock/ascii: patches walls (wall), bottom, top (patch)).
#include "foamFields.H"
#include "testHelpers.H"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace sph;
namespace fs = std::filesystem;

namespace
{

fs::path freshMeshCase(const std::string& name)
{
    const fs::path dir = fs::temp_directory_path() / ("sph4foam-testFoamFields-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir / "constant");
    fs::copy(fs::path("..") / "data" / "meshes" / "skewedBlock" / "ascii" / "constant" / "polyMesh",
             dir / "constant" / "polyMesh", fs::copy_options::recursive);
    return dir;
}

std::string text(const fs::path& f)
{
    std::ifstream is(f, std::ios::binary);
    std::ostringstream os;
    os << is.rdbuf();
    return os.str();
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

} // namespace

TEST(foamFields, writesWhatOpenFOAMReadsAndReadsBackExactly)
{
    const fs::path dir = freshMeshCase("write");
    const foam::polyMesh mesh(dir);
    std::vector<scalar> a(std::size_t(mesh.nCells()));
    std::vector<Vec3> u(a.size());
    for (std::size_t c = 0; c < a.size(); ++c)
    {
        a[c] = std::sqrt(2.0)*scalar(c) + 1e-300;                 // every digit matters
        u[c] = Vec3(-1.0/3, scalar(c), 1e17 + scalar(c));
    }
    foam::writeVolField(dir, "0.25", "alpha.water", mesh, a, foam::dimless);
    foam::writeVolField(dir, "0.25", "U.water", mesh, u, foam::dimVelocity);
    const std::string s = text(dir / "0.25" / "alpha.water"), v = text(dir / "0.25" / "U.water");
    EXPECT_TRUE(has(s, "class       volScalarField;") && has(s, "location    \"0.25\";") && has(s, "object      alpha.water;"));
    EXPECT_TRUE(has(s, "dimensions      [0 0 0 0 0 0 0];"));
    EXPECT_TRUE(has(s, "internalField   nonuniform List<scalar> \n" + std::to_string(mesh.nCells()) + "\n("));
    EXPECT_TRUE(has(v, "class       volVectorField;") && has(v, "dimensions      [0 1 -1 0 0 0 0];"));
    EXPECT_TRUE(has(v, "(-0.33333333333333331 0 1e+17)"));
    for (const auto& p : mesh.boundary())
        EXPECT_TRUE(has(s, "    " + p.name + "\n    {\n        type            zeroGradient;\n    }")) << p.name;
    // read back by the independent reader: the same doubles
    const std::vector<scalar> back = foam::readVolScalarField(dir, "0.25", "alpha.water", mesh.nCells());
    ASSERT_EQ(back.size(), a.size());
    for (std::size_t c = 0; c < a.size(); ++c) EXPECT_EQ(back[c], a[c]) << c;
    // no temporary left; a rewrite of the same class replaces the file
    for (const auto& e : fs::directory_iterator(dir / "0.25")) EXPECT_NE(e.path().filename().string()[0], '.');
    a[0] = 7;
    foam::writeVolField(dir, "0.25", "alpha.water", mesh, a, foam::dimless);
    EXPECT_EQ(foam::readVolScalarField(dir, "0.25", "alpha.water", mesh.nCells())[0], 7);
    EXPECT_EQ(foam::fileClass(dir / "0.25" / "U.water"), "volVectorField");
    EXPECT_EQ(foam::fileClass(dir / "0.25" / "none"), "");
}

TEST(foamFields, constraintAndProcessorPatches)
{
    const fs::path dir = freshMeshCase("patches");
    const foam::polyMesh mesh(dir);
    foam::polyPatch p;
    p.name = "sides";
    for (const char* t : {"empty", "wedge", "symmetryPlane", "symmetry", "cyclic", "cyclicAMI"})
    {
        p.type = t;
        EXPECT_EQ(foam::patchFieldEntry(mesh, p, "0"), "    sides\n    {\n        type            " + std::string(t)
                                                       + ";\n    }\n");
    }
    p.type = "processor";
    EXPECT_TRUE(has(foam::patchFieldEntry(mesh, p, "(0 0 0)"), "value           uniform (0 0 0);"));
    p.type = "fancy";
    const FatalError e = test::fatalOf([&] { foam::patchFieldEntry(mesh, p, "0"); });
    EXPECT_TRUE(has(e.what(), "fancy") && has(e.what(), "boundary")) << e.what();
}

TEST(foamFields, anotherClassOrSizeIsFatalAndWritesNothing)
{
    const fs::path dir = freshMeshCase("clash");
    const foam::polyMesh mesh(dir);
    const std::vector<Vec3> u(std::size_t(mesh.nCells()));
    foam::writeVolField(dir, "1", "alpha.water", mesh, u, foam::dimVelocity);
    const std::string before = text(dir / "1" / "alpha.water");
    const FatalError e = test::fatalOf([&]
    { foam::writeVolField(dir, "1", "alpha.water", mesh, std::vector<scalar>(u.size()), foam::dimless); });
    EXPECT_TRUE(has(e.what(), (dir / "1" / "alpha.water").string()) && has(e.what(), "volVectorField")) << e.what();
    EXPECT_EQ(text(dir / "1" / "alpha.water"), before);
    const FatalError s = test::fatalOf([&]
    { foam::writeVolField(dir, "1", "beta", mesh, std::vector<scalar>(3), foam::dimless); });
    EXPECT_TRUE(has(s.what(), "3 values")) << s.what();
    EXPECT_FALSE(fs::exists(dir / "1" / "beta"));
}
