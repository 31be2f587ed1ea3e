/*---------------------------------------------------------------------------*\
  sph4foam: the time directory <case>/<time>/ and the case's time series.

Description
    The atomic commit of a time (writeTimeDirectory: the hidden directory, the
    files written by vtkhdfIO.C and vtpIO.C, their completeness checked, the
    rename), writeParticleFiles, the series indices (particles.hdf.series,
    particles.pvd), listTimes, writeFileAtomic, the removal of incomplete writes
    and removeTimes (purge). The protocol: particleIO.H.
\*---------------------------------------------------------------------------*/
#include "particleIOInternal.H"
#include "Pstream.H"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace sph
{

using namespace particleIOInternal;

namespace
{

//- Flush a file or directory to disk. Off by default: atomicity against a killed run
//  comes from the rename alone; fsync only adds durability against power loss, at
//  up to a second per write on some file systems. SPH4FOAM_FSYNC=1 turns it on.
void fsyncPath(const fs::path& p)
{
    static const bool on = [] { const char* e = std::getenv("SPH4FOAM_FSYNC"); return e && *e == '1'; }();
    if (!on) return;
    const int fd = ::open(p.c_str(), O_RDONLY);
    if (fd >= 0) { ::fsync(fd); ::close(fd); }
}

bool parseTimeName(const std::string& name, scalar& t)
{
    if (name.empty() || name[0] == '.') return false;
    char* end = nullptr;
    t = std::strtod(name.c_str(), &end);
    return end && *end == '\0';
}

//- This rank's part of the files of a time in dir; the sizes the master checks
std::uint64_t writeFiles(const fs::path& dir, particleFields& P, const particleFileMeta& meta, bool vtp,
                         bool collective, writeStatus& st)
{
    h5init();
    writeVTKHDF(dir / "particles.hdf", P, meta, collective, st);
    return vtp ? writeVTP(dir / "particles.vtp", P, meta, collective, st) : 0;
}

//- The first error of any rank of a collective step (or this process's)
std::string agreed(const writeStatus& st, bool collective)
{
    return collective ? Pstream::firstError(st.error) : st.error;
}

//- Run a step, its exception (a file-system error) kept as the status' failure
template<class F>
void guarded(writeStatus& st, F&& step)
{
    if (!st.ok()) return;
    try { step(); }
    catch (...) { st.fail(toFatalError(std::current_exception()).message()); }
}

//- The complete files of a time: the .hdf opens and holds N particles, the .vtp
//  has its full size
void checkFiles(const fs::path& dir, std::uint64_t N, std::uint64_t vtpBytes, writeStatus& st)
{
    const fs::path hdf = dir / "particles.hdf";
    h5 f(H5Fopen(hdf.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    std::int64_t n = -1;
    if (f.id >= 0)
    {
        h5 ds(H5Dopen2(f, "VTKHDF/NumberOfPoints", H5P_DEFAULT), H5Dclose);
        if (ds.id < 0 || H5Dread(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &n) < 0) n = -1;
    }
    H5Eclear2(H5E_DEFAULT);
    if (n != std::int64_t(N))
        st.fail(writeError(hdf, 0, msg() << "the written file does not read back with its " << N << " particles"));
    const fs::path vtp = dir / "particles.vtp";
    std::error_code ec;
    if (vtpBytes && fs::file_size(vtp, ec) != vtpBytes)
        st.fail(writeError(vtp, 0, msg() << "the written file has " << fs::file_size(vtp, ec) << " bytes, not "
                           << vtpBytes));
}

//- Write text to file's temporary (.<name>.tmp<pid> beside it), flushed (SPH4FOAM_FSYNC)
fs::path writeTemporary(const fs::path& file, const std::string& text, const std::string& pid)
{
    const fs::path tmp = file.parent_path() / ("." + file.filename().string() + ".tmp" + pid);
    errno = 0;
    std::ofstream os(tmp);
    os << text;
    os.close();
    if (!os)
    {
        const int err = errno;
        std::error_code ec;
        fs::remove(tmp, ec);
        fatalError(writeError(tmp, err, "write"), "writeFileAtomic");
    }
    fsyncPath(tmp);
    return tmp;
}

const char* const indexNames[2] = {"particles.hdf.series", "particles.pvd"};

//- The text of particles.hdf.series and particles.pvd: the complete times of
//  caseDir, with 'adding' (a time written and not yet in place, with a .vtp or
//  not) and without 'dropping' (times about to be removed)
std::array<std::string, 2> indexTexts(const fs::path& caseDir, const std::string& adding = "", bool addingVtp = false,
                                      const std::vector<std::string>& dropping = {})
{
    struct entry { scalar t; std::string name; bool vtp; };
    std::vector<entry> times;
    for (const auto& [t, name] : listTimes(caseDir))
        if (name != adding && std::find(dropping.begin(), dropping.end(), name) == dropping.end())
            times.push_back({t, name, fs::exists(caseDir / name / "particles.vtp")});
    scalar tAdd;
    if (!adding.empty() && parseTimeName(adding, tAdd)) times.push_back({tAdd, adding, addingVtp});
    std::stable_sort(times.begin(), times.end(), [](const entry& a, const entry& b) { return a.t < b.t; });
    std::ostringstream js, pvd;
    js.precision(17);
    pvd.precision(17);
    js << "{\n  \"file-series-version\" : \"1.0\",\n  \"files\" : [\n";
    pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
        << "  <Collection>\n";
    bool first = true;
    for (const auto& e : times)
    {
        js << (first ? "" : ",\n") << "    { \"name\" : \"" << e.name << "/particles.hdf\", \"time\" : " << e.t << " }";
        first = false;
        if (e.vtp)
            pvd << "    <DataSet timestep=\"" << e.t << "\" part=\"0\" file=\"" << e.name << "/particles.vtp\"/>\n";
    }
    js << "\n  ]\n}\n";
    pvd << "  </Collection>\n</VTKFile>\n";
    return {js.str(), pvd.str()};
}

//- Both indices replaced atomically (temporaries, then renames)
void writeIndices(const fs::path& caseDir, const std::array<std::string, 2>& texts)
{
    const std::string pid = std::to_string(::getpid());
    fs::path tmp[2];
    try
    {
        for (int k = 0; k < 2; ++k) tmp[k] = writeTemporary(caseDir / indexNames[k], texts[k], pid);
    }
    catch (...)
    {
        std::error_code ec;
        for (const auto& t : tmp) if (!t.empty()) fs::remove(t, ec);
        throw;
    }
    for (int k = 0; k < 2; ++k) fs::rename(tmp[k], caseDir / indexNames[k]);
}

} // namespace

void writeParticleFiles(const fs::path& dir, particleFields& P, const particleFileMeta& meta, bool vtkhdf, bool vtp,
                        bool collective)
{
    // The restart state must always be written
    (void)vtkhdf;
    writeStatus st;
    writeFiles(dir, P, meta, vtp, collective, st);
    const std::string error = agreed(st, collective);
    if (!error.empty()) Pstream::fatalErrorEveryRank(error, "writeParticleFiles");
}

void writeTimeDirectory(const fs::path& caseDir, const std::string& timeName, particleFields& P,
                        const particleFileMeta& meta, bool vtkhdf, bool vtp, bool collective)
{
    // Each step is checked on every rank and the ranks agree before the next one
    // (a failure on any rank: no rename, the hidden files removed, the same error
    // on every rank). The order: (1) the files into the hidden directory, (2)
    // checked complete, (3) the new indices into temporaries, (4) the rename of
    // the directory (the commit), (5) the renames of the indices. So an index
    // never lists a time that is not there; a run killed between (4) and (5)
    // leaves index temporaries, from which the next run rebuilds the indices
    // (removeIncompleteWrites).
    (void)vtkhdf;   // the restart state is always written
    const bool root = !collective || Pstream::master();
    const std::string pid = collective ? Pstream::broadcast(std::to_string(::getpid())) : std::to_string(::getpid());
    const fs::path tmp = caseDir / ("." + timeName + ".tmp" + pid);
    const fs::path target = caseDir / timeName;
    const std::uint64_t N = collective ? std::uint64_t(Pstream::reduceSum((long long)P.nOwned)) : P.nOwned;
    fs::path indexTmp[2];
    writeStatus st;
    auto abandon = [&](const std::string& error)
    {
        if (root)
        {
            std::error_code ec;
            fs::remove_all(tmp, ec);
            for (const auto& t : indexTmp) if (!t.empty()) fs::remove(t, ec);
        }
        Pstream::fatalErrorEveryRank(error + "\nTime " + timeName + " was not written: " + caseDir.string()
                                     + " holds the times written before, unchanged", "writeTimeDirectory");
    };
    auto check = [&]() { const std::string e = agreed(st, collective); if (!e.empty()) abandon(e); };

    if (root)
        guarded(st, [&]
        {
            // parallel HDF5 cannot fail halfway on some ranks: their close then waits
            // in different collectives (a hang). So a collective write first checks
            // that the time fits (~150 bytes a particle in each file, and headers)
            const std::uintmax_t need = N*(vtp ? 300 : 150) + 65536, free = fs::space(caseDir).available;
            if (collective && free < need)
                st.fail(writeError(tmp, ENOSPC, msg() << "the time needs about " << need/1024 << " kB, "
                                   << free/1024 << " kB are free"));
            if (!st.ok()) return;
            std::error_code ec;
            fs::remove_all(tmp, ec);
            fs::create_directories(tmp);
            // keep any other files the user put in an existing time directory
            if (fs::is_directory(target))
                for (const auto& e : fs::directory_iterator(target))
                {
                    const auto fn = e.path().filename().string();
                    if (fn != "particles.hdf" && fn != "particles.vtp")
                        fs::copy(e.path(), tmp / fn, fs::copy_options::recursive);
                }
        });
    check();
    std::uint64_t vtpBytes = 0;
    guarded(st, [&] { vtpBytes = writeFiles(tmp, P, meta, vtp, collective, st); });
    check();
    if (root)
        guarded(st, [&]
        {
            checkFiles(tmp, N, vtpBytes, st);
            if (!st.ok()) return;
            fsyncPath(tmp / "particles.hdf");
            if (vtp) fsyncPath(tmp / "particles.vtp");
            fsyncPath(tmp);
            const auto texts = indexTexts(caseDir, timeName, vtp);
            for (int k = 0; k < 2; ++k) indexTmp[k] = writeTemporary(caseDir / indexNames[k], texts[k], pid);
        });
    check();
    if (root)
    {
        // a termination signal waits until the renames are done
        Pstream::noInterrupt commit;
        guarded(st, [&]
        {
            if (fs::exists(target))
            {
                const fs::path old = caseDir / ("." + timeName + ".old" + pid);
                std::error_code ec;
                fs::remove_all(old, ec);
                fs::rename(target, old);
                fs::rename(tmp, target, ec);
                if (ec)
                {
                    fs::rename(old, target);
                    throw fs::filesystem_error("cannot rename", tmp, target, ec);
                }
                fs::remove_all(old, ec);
            }
            else fs::rename(tmp, target);
        });
        if (st.ok())
        {
            fsyncPath(caseDir);
            guarded(st, [&] { for (int k = 0; k < 2; ++k) fs::rename(indexTmp[k], caseDir / indexNames[k]); });
            if (!st.ok())
                st.error += "\nTime " + timeName + " was written, the indices not yet: the next run rebuilds them";
        }
    }
    const std::string error = agreed(st, collective);
    if (!error.empty())
    {
        if (fs::exists(target) && !fs::exists(tmp)) Pstream::fatalErrorEveryRank(error, "writeTimeDirectory");
        abandon(error);
    }
}

std::vector<std::pair<scalar, std::string>> listTimes(const fs::path& caseDir)
{
    std::vector<std::pair<scalar, std::string>> times;
    if (!fs::is_directory(caseDir)) return times;
    for (const auto& e : fs::directory_iterator(caseDir))
    {
        if (!e.is_directory()) continue;
        const std::string name = e.path().filename().string();
        scalar t;
        if (parseTimeName(name, t) && fs::exists(e.path() / "particles.hdf")) times.emplace_back(t, name);
    }
    std::sort(times.begin(), times.end());
    return times;
}

void writeFileAtomic(const fs::path& file, const std::string& text)
{
    fs::rename(writeTemporary(file, text, std::to_string(::getpid())), file);
}

void writeSeriesIndices(const fs::path& caseDir)
{
    writeIndices(caseDir, indexTexts(caseDir));
}

void removeTimes(const fs::path& caseDir, const std::vector<std::string>& names)
{
    if (names.empty()) return;
    // the indices first: they never list a time that is gone
    writeIndices(caseDir, indexTexts(caseDir, "", false, names));
    std::error_code ec;
    for (const auto& name : names) fs::remove_all(caseDir / name, ec);
}

int removeIncompleteWrites(const fs::path& caseDir)
{
    // ".<time>.tmp<pid>": an interrupted write, never complete: remove (also an
    // index's temporary: the indices are then rebuilt from the complete times).
    // ".<time>.old<pid>": the previous version of a time being replaced; if the
    // replacement did not arrive it is the valid copy: restore it.
    int n = 0;
    std::error_code ec;
    std::vector<fs::path> entries;
    for (const auto& e : fs::directory_iterator(caseDir)) entries.push_back(e.path());
    // only names of exactly that form are touched (a user's .tmpdata/ or
    // .results.old/ stays): the part before the marker a time (or an index's
    // name for .tmp), the part after it a pid
    auto split = [](const std::string& name, const char* marker, std::string& base)
    {
        if (name.size() < 2 || name[0] != '.') return false;
        const auto pos = name.rfind(marker);
        if (pos == std::string::npos || pos < 2) return false;
        const std::string pid = name.substr(pos + 4);
        if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) return false;
        base = name.substr(1, pos - 1);
        return true;
    };
    auto isTime = [](const std::string& s)
    {
        char* end = nullptr;
        std::strtod(s.c_str(), &end);
        return !s.empty() && end == s.c_str() + s.size();
    };
    auto isIndex = [](const std::string& s)
    {
        auto ends = [&](const std::string& suffix)
        { return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0; };
        return ends(".series") || ends(".pvd");
    };
    for (const auto& path : entries)
    {
        const std::string name = path.filename().string();
        std::string base;
        if (split(name, ".old", base) && isTime(base) && fs::is_directory(path))
        {
            const fs::path target = caseDir / base;
            if (!fs::exists(target)) fs::rename(path, target, ec);
            else fs::remove_all(path, ec);
            n += !ec;
        }
        else if (split(name, ".tmp", base) && (isTime(base) || isIndex(base)))
        {
            fs::remove_all(path, ec);
            n += !ec;
        }
    }
    if (n) writeSeriesIndices(caseDir);
    return n;
}

} // namespace sph
