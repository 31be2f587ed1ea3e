#include "foamFields.H"
#include "error.H"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <regex>
#include <type_traits>

namespace sph
{
namespace foam
{

namespace fs = std::filesystem;

namespace
{

const char* const fn = "sph::foam::writeVolField";

//- Patch types whose field takes the same (constraint) type
const std::vector<std::string> constraintTypes{"empty", "wedge", "symmetryPlane", "symmetry", "cyclic", "cyclicAMI",
                                               "cyclicACMI", "cyclicSlip", "nonuniformTransformCyclic"};
//- ... and those among them that also need a value (the neighbour's data, refreshed on reading)
const std::vector<std::string> processorTypes{"processor", "processorCyclic"};
//- Physical patches: the projected fields have no boundary condition of their own
const std::vector<std::string> plainTypes{"patch", "wall", "mappedPatch", "mappedWall"};

bool in(const std::vector<std::string>& list, const std::string& s)
{
    return std::find(list.begin(), list.end(), s) != list.end();
}

//- 17 significant digits: the shortest text that reads back to the same double
void put(std::string& out, scalar v)
{
    std::array<char, 32> b;
    const auto r = std::to_chars(b.data(), b.data() + b.size(), v, std::chars_format::general, 17);
    out.append(b.data(), r.ptr);
}

void put(std::string& out, const Vec3& v)
{
    out += '(';
    put(out, v.x); out += ' ';
    put(out, v.y); out += ' ';
    put(out, v.z); out += ')';
}

template<class T>
std::string fieldText(const std::string& className, const std::string& time, const std::string& name,
                      const polyMesh& mesh, const std::vector<T>& values, const std::string& dimensions,
                      const std::string& listType)
{
    std::string out;
    out.reserve(values.size()*(std::is_same_v<T, Vec3> ? 60 : 20) + 4096);
    out += "/*--------------------------------*- C++ -*----------------------------------*\\\n"
           "  Written by sph4foam\n"
           "\\*---------------------------------------------------------------------------*/\n"
           "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       " + className
         + ";\n    location    \"" + time + "\";\n    object      " + name + ";\n}\n"
           "// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //\n\n"
           "dimensions      " + dimensions + ";\n\n"
           "internalField   nonuniform List<" + listType + "> \n" + std::to_string(values.size()) + "\n(\n";
    for (const T& v : values) { put(out, v); out += '\n'; }
    out += ")\n;\n\nboundaryField\n{\n";
    for (const polyPatch& p : mesh.boundary())
        out += patchFieldEntry(mesh, p, std::is_same_v<T, Vec3> ? "(0 0 0)" : "0");
    out += "}\n\n\n// ************************************************************************* //\n";
    return out;
}

void writeAtomic(const fs::path& file, const std::string& text)
{
    std::error_code ec;
    fs::create_directories(file.parent_path(), ec);
    if (ec) fatalError(fileErrorMessage("create", file.parent_path(), ec.value()), fn);
    // the temporary sits beside the target: rename is then atomic (same file system)
    const fs::path tmp = file.parent_path() / ("." + file.filename().string() + ".tmp");
    {
        std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
        if (!os) fatalError(fileErrorMessage("write", tmp, errno), fn);
        os.write(text.data(), std::streamsize(text.size()));
        os.flush();
        if (!os)
        {
            const int err = errno;
            os.close();
            fs::remove(tmp, ec);
            fatalError(fileErrorMessage("write", file, err), fn);
        }
    }
    fs::rename(tmp, file, ec);
    if (ec)
    {
        std::error_code ignore;
        fs::remove(tmp, ignore);
        fatalError(fileErrorMessage("write", file, ec.value()), fn);
    }
}

template<class T>
void writeField(const fs::path& caseDir, const std::string& time, const std::string& name, const polyMesh& mesh,
                const std::vector<T>& values, const std::string& dimensions, const std::string& className,
                const std::string& listType)
{
    if (label(values.size()) != mesh.nCells())
        fatalError(msg() << "field " << name << " has " << values.size() << " values for " << mesh.nCells()
                   << " cells of " << mesh.meshDir().string(), fn);
    const fs::path file = caseDir / time / name;
    checkTarget(file, className);
    writeAtomic(file, fieldText(className, time, name, mesh, values, dimensions, listType));
}

} // namespace


std::string fileClass(const fs::path& file)
{
    std::ifstream is(file, std::ios::binary);
    if (!is) return "";
    // the header is at the top: its class is within the first few kB
    std::string head(8192, '\0');
    is.read(head.data(), std::streamsize(head.size()));
    head.resize(std::size_t(is.gcount()));
    static const std::regex re(R"(FoamFile\s*\{[^}]*\bclass\s+([A-Za-z0-9_<>:]+)\s*;)");
    std::smatch m;
    return std::regex_search(head, m, re) ? m[1].str() : std::string("(no FoamFile header)");
}

void checkTarget(const fs::path& file, const std::string& className)
{
    std::error_code ec;
    if (!fs::exists(file, ec)) return;
    const std::string c = fileClass(file);
    if (c != className)
        fatalError(msg() << "Cannot write the " << className << " " << file.string() << ": a file of class " << c
                   << " is there already (another field of the same name). Set fieldSuffix (e.g. SPH) so that "
                      "the projected fields get names of their own, or remove the file", fn);
}

std::string patchFieldEntry(const polyMesh& mesh, const polyPatch& p, const std::string& zero)
{
    std::string type;
    bool value = false;
    if (in(plainTypes, p.type)) type = "zeroGradient";
    else if (in(constraintTypes, p.type)) type = p.type;
    else if (in(processorTypes, p.type)) { type = p.type; value = true; }
    else
    {
        std::vector<std::string> known = plainTypes;
        known.insert(known.end(), constraintTypes.begin(), constraintTypes.end());
        known.insert(known.end(), processorTypes.begin(), processorTypes.end());
        fatalIOError(msg() << "Patch " << p.name << " of " << (mesh.meshDir() / "boundary").string()
                     << " has type " << p.type << ", for which no field boundary condition is known here",
                     SourceLocation{(mesh.meshDir() / "boundary").string(), 0}, p.name + ".type", known, fn);
    }
    std::string e = "    " + p.name + "\n    {\n        type            " + type + ";\n";
    if (value) e += "        value           uniform " + zero + ";\n";
    return e + "    }\n";
}

void writeVolField(const fs::path& caseDir, const std::string& time, const std::string& name, const polyMesh& mesh,
                   const std::vector<scalar>& values, const std::string& dimensions)
{
    writeField(caseDir, time, name, mesh, values, dimensions, "volScalarField", "scalar");
}

void writeVolField(const fs::path& caseDir, const std::string& time, const std::string& name, const polyMesh& mesh,
                   const std::vector<Vec3>& values, const std::string& dimensions)
{
    writeField(caseDir, time, name, mesh, values, dimensions, "volVectorField", "vector");
}

} // namespace foam
} // namespace sph
