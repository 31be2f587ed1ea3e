/*---------------------------------------------------------------------------*\
  sph4foam: reading OpenFOAM's files: the FoamFile header, lists (ASCII,
  binary, gzip), a case's mesh directory and time directories (see polyMesh.H)
\*---------------------------------------------------------------------------*/
#include "foamFileParse.H"

#include "error.H"

#include <zlib.h>

#include <algorithm>
#include <type_traits>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace sph
{
namespace foam
{

namespace parse
{

// binary vectorFields are read straight into Vec3 storage
static_assert(sizeof(Vec3) == 3 * sizeof(scalar), "Vec3 is three packed scalars");

//- 1-based line of text position 'pos' (error messages only)
int lineAt(const std::string& text, std::size_t pos)
{
    pos = std::min(pos, text.size());
    return 1 + int(std::count(text.begin(), text.begin() + std::ptrdiff_t(pos), '\n'));
}

//- An error in file f at text position pos; 'what' is the entry named, unless
//  it is the mesh file's own list ("points", "faces offsets"): then the file
//  is the entry, and "points.points" would say it twice
[[noreturn]] void fileFatal(const foamFile& f, std::size_t pos, const std::string& what,
                            const std::string& message)
{
    bool own = false;
    for (const char* name : {"points", "faces", "owner", "neighbour", "boundary"})
    {
        own = own || what.rfind(name, 0) == 0;
    }
    fatalIOError(message, SourceLocation{f.path.string(), lineAt(f.text, pos)}, own ? "" : what, {}, fn);
}

//- The whole of a plain or gzip file (zlib reads both)
std::string readWhole(const fs::path& file)
{
    gzFile gz = gzopen(file.c_str(), "rb");
    if (!gz)
    {
        fatalError(fileErrorMessage("read", file, errno), fn);
    }
    gzbuffer(gz, 1 << 20);
    std::string text;
    std::vector<char> buf(1 << 20);
    for (;;)
    {
        const int n = gzread(gz, buf.data(), unsigned(buf.size()));
        if (n < 0)
        {
            int code = 0;
            std::string why = gzerror(gz, &code);
            gzclose(gz);
            // zlib's text starts with the path, already in the message
            if (why.rfind(file.string() + ": ", 0) == 0) why.erase(0, file.string().size() + 2);
            fatalError(msg() << "Cannot read " << file.string() << ": " << why
                       << ". The file is damaged: write the mesh again.", fn);
        }
        if (n == 0) break;
        text.append(buf.data(), std::size_t(n));
    }
    // a gzip file cut short reads as a shorter text; zlib reports it at close
    int code = 0;
    const std::string why = gzerror(gz, &code);
    const int rc = gzclose(gz);
    if (rc == Z_BUF_ERROR || (code != Z_OK && code != Z_STREAM_END))
    {
        fatalError(msg() << "Cannot read " << file.string() << ": the compressed file is cut short"
                   << (why.empty() ? "" : " (" + why + ")") << ". Write the mesh again.", fn);
    }
    return text;
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

//- Skip white space and C/C++ comments (ASCII parts of a file)
void skipSpace(const std::string& t, std::size_t& p)
{
    const std::size_t n = t.size();
    while (p < n)
    {
        if (isSpace(t[p])) { ++p; continue; }
        if (t[p] == '/' && p + 1 < n && t[p + 1] == '/')
        {
            while (p < n && t[p] != '\n') ++p;
            continue;
        }
        if (t[p] == '/' && p + 1 < n && t[p + 1] == '*')
        {
            const std::size_t e = t.find("*/", p + 2);
            p = (e == std::string::npos) ? n : e + 2;
            continue;
        }
        break;
    }
}

std::string near(const std::string& t, std::size_t p)
{
    if (p >= t.size()) return "end of file";
    std::string s;
    for (std::size_t i = p; i < t.size() && s.size() < 12 && !isSpace(t[i]); ++i)
    {
        const unsigned char c = static_cast<unsigned char>(t[i]);
        s += (c >= 32 && c < 127) ? char(c) : '?';
    }
    return "'" + s + "'";
}

void expectChar(const foamFile& f, std::size_t& p, char c, const std::string& what)
{
    skipSpace(f.text, p);
    if (p >= f.text.size() || f.text[p] != c)
    {
        fileFatal(f, p, what, msg() << "Expected '" << c << "' in " << what << ", found "
                  << near(f.text, p) << (p >= f.text.size() ? " (the file is cut short)" : "")
                  << ". Write the mesh again.");
    }
    ++p;
}

label parseLabel(const foamFile& f, std::size_t& p, const std::string& what)
{
    skipSpace(f.text, p);
    label v = 0;
    const char* b = f.text.data() + p;
    const char* e = f.text.data() + f.text.size();
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || (r.ptr < e && (*r.ptr == '.' || *r.ptr == 'e' || *r.ptr == 'E')))
    {
        fileFatal(f, p, what, msg() << "Expected an integer in " << what << ", found " << near(f.text, p)
                  << (p >= f.text.size() ? " (the file is cut short)" : "") << ".");
    }
    p += std::size_t(r.ptr - b);
    return v;
}

scalar parseScalar(const foamFile& f, std::size_t& p, const std::string& what)
{
    skipSpace(f.text, p);
    scalar v = 0;
    const char* b = f.text.data() + p;
    const char* e = f.text.data() + f.text.size();
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || !std::isfinite(v))
    {
        fileFatal(f, p, what, msg() << "Expected a finite number in " << what << ", found "
                  << near(f.text, p) << (p >= f.text.size() ? " (the file is cut short)" : "") << ".");
    }
    p += std::size_t(r.ptr - b);
    return v;
}

//- The list size "N" and the opening delimiter: '(' , '{' (uniform) or, for an
//  empty binary list as OpenFOAM v1912 writes it, nothing ('\0')
char listStart(const foamFile& f, std::size_t& p, const std::string& what, label& n)
{
    skipSpace(f.text, p);
    if (p >= f.text.size())
    {
        fileFatal(f, p, what, msg() << "The " << what << " list is missing (the file ends after its header).");
    }
    n = parseLabel(f, p, what);
    if (n < 0)
    {
        fileFatal(f, p, what, msg() << "Negative size " << n << " of the " << what << " list.");
    }
    std::size_t q = p;
    skipSpace(f.text, q);
    if (q < f.text.size() && (f.text[q] == '(' || f.text[q] == '{'))
    {
        p = q + 1;
        return f.text[q];
    }
    if (n == 0 && f.format == "binary") return '\0';
    fileFatal(f, q, what, msg() << "Expected '(' after the size " << n << " of the " << what
              << " list, found " << near(f.text, q) << ".");
}

//- n binary values of 'bytes' bytes each from p; the list's ')' after them
template<class Out>
void readBinary(const foamFile& f, std::size_t& p, const std::string& what, std::size_t count,
                int bytes, bool integer, Out* out)
{
    const std::size_t need = count * std::size_t(bytes);
    if (f.text.size() < p || f.text.size() - p < need + 1)
    {
        fileFatal(f, p, what, msg() << "The binary " << what << " list is cut short: it needs "
                  << need << " bytes, the file has " << (f.text.size() > p ? f.text.size() - p : 0)
                  << " left. Write the mesh again.");
    }
    const char* src = f.text.data() + p;
    for (std::size_t i = 0; i < count; ++i, src += bytes)
    {
        if (integer)
        {
            if (bytes == 4) { std::int32_t v; std::memcpy(&v, src, 4); out[i] = Out(v); }
            else            { std::int64_t v; std::memcpy(&v, src, 8); out[i] = Out(v); }
        }
        else
        {
            if (bytes == 8) { double v; std::memcpy(&v, src, 8); out[i] = Out(v); }
            else            { float v; std::memcpy(&v, src, 4); out[i] = Out(v); }
        }
    }
    p += need;
    if (f.text[p] != ')')
    {
        fileFatal(f, p, what, msg() << "The binary " << what << " list does not end with ')' after its "
                  << count << " values: the file is damaged or its arch \"label=" << 8 * f.labelBytes
                  << ";scalar=" << 8 * f.scalarBytes << "\" is not the one it was written with.");
    }
    ++p;
}

//- Read a header keyword value or its OpenFOAM default
word headerWord(const dictionary& h, const word& key, const word& deflt)
{
    const entry* e = h.findEntry(key);
    if (!e || e->isDict() || e->tokens().empty()) return deflt;
    return e->tokens().front().text;
}

} // namespace parse

using namespace parse;


// * * * * * * * * * * * * * * * * foamFile  * * * * * * * * * * * * * * * //

foamFile foamFile::read(const fs::path& file)
{
    foamFile f;
    fs::path gz = file;
    gz += ".gz";
    std::error_code ec;
    if (fs::is_regular_file(file, ec)) f.path = file;
    else if (fs::is_regular_file(gz, ec)) f.path = gz;
    else
    {
        fatalError(msg() << "Cannot find file " << file.string() << " (nor " << gz.filename().string()
                   << "). The mesh is incomplete: run blockMesh (or the mesher) for this case, or "
                      "name the case holding the mesh with meshCase.", fn);
    }
    f.text = readWhole(f.path);

    // the header: "FoamFile { ... }" after the banner comments
    std::size_t p = 0;
    skipSpace(f.text, p);
    if (f.text.compare(p, 8, "FoamFile") != 0)
    {
        fatalIOError(msg() << "No FoamFile header at the start of " << f.path.string()
                     << ", found " << near(f.text, p) << ". This is not an OpenFOAM file.",
                     SourceLocation{f.path.string(), lineAt(f.text, p)}, "FoamFile", {}, fn);
    }
    const std::size_t close = f.text.find('}', p);
    if (close == std::string::npos)
    {
        fatalIOError(msg() << "The FoamFile header of " << f.path.string() << " has no closing '}'.",
                     SourceLocation{f.path.string(), lineAt(f.text, p)}, "FoamFile", {}, fn);
    }
    const dictionary top = dictionary::parse(f.text.substr(0, close + 1), f.path.string());
    f.header = top.subDict("FoamFile");
    f.body = close + 1;

    f.format = f.header.getWord("format", {"ascii", "binary"}, "ascii");
    f.className = headerWord(f.header, "class", "");
    const word arch = headerWord(f.header, "arch", "LSB;label=32;scalar=64");
    if (arch.find("MSB") != word::npos)
    {
        fatalIOError(msg() << "Big-endian (MSB) binary files are not supported; write the mesh with "
                              "writeFormat ascii, or on a little-endian machine.",
                     f.header.location("arch"), f.header.scopedKey("arch"), {}, fn);
    }
    const auto width = [&](const char* key, int deflt) {
        const std::size_t at = arch.find(key);
        if (at == word::npos) return deflt;
        const int bits = std::atoi(arch.c_str() + at + std::strlen(key));
        if (bits != 32 && bits != 64)
        {
            fatalIOError(msg() << "Unsupported " << key << bits << " in arch \"" << arch
                         << "\": 32 or 64 bits.", f.header.location("arch"),
                         f.header.scopedKey("arch"), {}, fn);
        }
        return bits / 8;
    };
    f.labelBytes = width("label=", 4);
    f.scalarBytes = width("scalar=", 8);
    return f;
}

void foamFile::checkClass(const std::vector<word>& classes) const
{
    if (std::find(classes.begin(), classes.end(), className) == classes.end())
    {
        fatalIOError(msg() << "Wrong class '" << className << "' of " << path.string(),
                     header.location("class"), header.scopedKey("class"), classes, fn);
    }
}


// * * * * * * * * * * * * * * * * lists * * * * * * * * * * * * * * * * * //

//- A list of labels or scalars: uniform N{v}, empty, binary or ASCII N(...)
template<class T>
std::vector<T> readPrimitiveList(const foamFile& f, std::size_t& pos, const std::string& what)
{
    constexpr bool isLabel = std::is_same_v<T, label>;
    const auto parse = [&] { if constexpr (isLabel) return parseLabel(f, pos, what); else return parseScalar(f, pos, what); };
    label n = 0;
    const char open = listStart(f, pos, what, n);
    std::vector<T> v;
    if (open == '{')
    {
        v.assign(std::size_t(n), parse());
        expectChar(f, pos, '}', what);
        return v;
    }
    if (open == '\0') return v;
    v.resize(std::size_t(n));
    if (f.format == "binary")
    {
        readBinary(f, pos, what, v.size(), isLabel ? f.labelBytes : f.scalarBytes, isLabel, v.data());
        return v;
    }
    for (T& x : v) x = parse();
    expectChar(f, pos, ')', what);
    return v;
}

std::vector<label> readLabelList(const foamFile& f, std::size_t& pos, const std::string& what)
{
    return readPrimitiveList<label>(f, pos, what);
}

std::vector<scalar> readScalarList(const foamFile& f, std::size_t& pos, const std::string& what)
{
    return readPrimitiveList<scalar>(f, pos, what);
}

std::vector<Vec3> readVectorList(const foamFile& f, std::size_t& pos, const std::string& what)
{
    label n = 0;
    const char open = listStart(f, pos, what, n);
    std::vector<Vec3> v;
    const auto one = [&]() {
        Vec3 x;
        expectChar(f, pos, '(', what);
        x.x = parseScalar(f, pos, what);
        x.y = parseScalar(f, pos, what);
        x.z = parseScalar(f, pos, what);
        expectChar(f, pos, ')', what);
        return x;
    };
    if (open == '{')
    {
        v.assign(std::size_t(n), one());
        expectChar(f, pos, '}', what);
        return v;
    }
    if (open == '\0') return v;
    v.resize(std::size_t(n));
    if (f.format == "binary")
    {
        readBinary(f, pos, what, 3 * v.size(), f.scalarBytes, false, reinterpret_cast<scalar*>(v.data()));
        return v;
    }
    for (Vec3& x : v) x = one();
    expectChar(f, pos, ')', what);
    return v;
}

namespace parse
{

//- The end of the data: only white space and comments may follow
void expectEnd(const foamFile& f, std::size_t p, const std::string& what)
{
    skipSpace(f.text, p);
    if (p < f.text.size())
    {
        fileFatal(f, p, what, msg() << "Unexpected " << near(f.text, p) << " after the " << what
                  << " list.");
    }
}

} // namespace parse


// * * * * * * * * * * * * * * * * cases * * * * * * * * * * * * * * * * * //

fs::path meshCaseDirectory(const dictionary& dict, const fs::path& caseDir)
{
    if (!dict.found("meshCase")) return caseDir;
    const fs::path rel = dict.get<word>("meshCase");
    const fs::path dir = rel.is_absolute() ? rel : caseDir / rel;
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
    {
        fatalIOError(msg() << "The meshCase directory " << dir.string()
                     << " does not exist. Name the OpenFOAM case holding the mesh (relative to "
                     << caseDir.string() << ").",
                     dict.location("meshCase"), dict.scopedKey("meshCase"), {}, fn);
    }
    if (!fs::is_directory(dir / "constant" / "polyMesh", ec))
    {
        fatalIOError(msg() << "The meshCase " << dir.string()
                     << " has no constant/polyMesh: run blockMesh (or the mesher) there, or name "
                        "another case.",
                     dict.location("meshCase"), dict.scopedKey("meshCase"), {}, fn);
    }
    return dir;
}

std::vector<std::string> timeDirectories(const fs::path& caseDir)
{
    std::vector<std::pair<scalar, std::string>> times;
    std::error_code ec;
    for (const auto& de : fs::directory_iterator(caseDir, ec))
    {
        if (!de.is_directory(ec)) continue;
        const std::string name = de.path().filename().string();
        scalar t = 0;
        const auto r = std::from_chars(name.data(), name.data() + name.size(), t);
        if (r.ec == std::errc() && r.ptr == name.data() + name.size() && std::isfinite(t))
        {
            times.emplace_back(t, name);
        }
    }
    std::sort(times.begin(), times.end());
    std::vector<std::string> names;
    for (const auto& t : times) names.push_back(t.second);
    return names;
}

std::vector<scalar> readVolScalarField(const fs::path& caseDir, const std::string& time,
                                       const std::string& name, label nCells)
{
    const foamFile f = foamFile::read(caseDir / time / name);
    f.checkClass({"volScalarField"});
    // "internalField uniform v;" or "internalField nonuniform List<scalar> N(...);"
    const std::size_t at = f.text.find("internalField", f.body);
    if (at == std::string::npos)
    {
        fileFatal(f, f.body, "internalField", msg() << "No internalField entry in " << f.path.string() << ".");
    }
    std::size_t p = at + 13;
    skipSpace(f.text, p);
    std::vector<scalar> v;
    if (f.text.compare(p, 7, "uniform") == 0)
    {
        p += 7;
        v.assign(std::size_t(nCells), parseScalar(f, p, "internalField"));
    }
    else if (f.text.compare(p, 10, "nonuniform") == 0)
    {
        p += 10;
        skipSpace(f.text, p);
        if (f.text.compare(p, 12, "List<scalar>") == 0) p += 12;
        v = readScalarList(f, p, "internalField");
    }
    else
    {
        fileFatal(f, p, "internalField", msg() << "Expected uniform or nonuniform, found " << near(f.text, p) << ".");
    }
    if (label(v.size()) != nCells)
    {
        fileFatal(f, at, "internalField", msg() << "The internalField has " << v.size()
                  << " values, the mesh has " << nCells << " cells: the field belongs to another mesh.");
    }
    return v;
}

} // namespace foam
} // namespace sph
