#include "particleIO.H"
#include "error.H"
#include "Pstream.H"

#include <mpi.h>
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <type_traits>
#include <unistd.h>

namespace sph
{

namespace fs = std::filesystem;

namespace
{

// ------------------------------------------------------------ HDF5 helpers

//- RAII handle for an hid_t with its close function
struct h5
{
    hid_t id = -1;
    herr_t (*close)(hid_t) = nullptr;
    h5(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
    ~h5() { if (id >= 0 && close) close(id); }
    h5(const h5&) = delete;
    h5& operator=(const h5&) = delete;
    operator hid_t() const { return id; }
};

void h5check(hid_t id, const std::string& what, const fs::path& file)
{
    if (id < 0) fatalError("HDF5 failed to " + what + " in " + file.string(), "particleIO");
}

template<class T> hid_t h5type();
template<> hid_t h5type<double>() { return H5T_NATIVE_DOUBLE; }
template<> hid_t h5type<std::int64_t>() { return H5T_NATIVE_INT64; }
template<> hid_t h5type<std::int32_t>() { return H5T_NATIVE_INT32; }
template<> hid_t h5type<std::uint8_t>() { return H5T_NATIVE_UINT8; }

template<class T> hid_t h5fileType();
template<> hid_t h5fileType<double>() { return H5T_IEEE_F64LE; }
template<> hid_t h5fileType<std::int64_t>() { return H5T_STD_I64LE; }
template<> hid_t h5fileType<std::int32_t>() { return H5T_STD_I32LE; }
template<> hid_t h5fileType<std::uint8_t>() { return H5T_STD_U8LE; }

//- The rows [off, off + n) of a dataset of N rows that this process writes; in a
//  collective write every rank writes its own rows of one file (MPI-IO)
struct rows
{
    hsize_t off = 0, n = 0, N = 0;
    bool collective = false;
    static rows whole(hsize_t n) { return {0, n, n, false}; }
    //- One row written by the master (a collective file's small datasets)
    rows single() const { return {0, hsize_t(!collective || Pstream::master() ? 1 : 0), 1, collective}; }
};

//- HDF5 quiet (its error stack goes into our message instead of HDF5-DIAG lines on
//  stderr) and without its exit handler: after a failed close (a full disk) the
//  handler flushed the half-closed file again at exit, and crashed
void h5init()
{
    static const bool once = [] { H5dont_atexit(); H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); return true; }();
    (void)once;
}

//- The first failure of this process's part of a write (empty: none)
struct writeStatus
{
    std::string error;
    void fail(const std::string& what) { if (error.empty()) error = what; }
    bool ok() const { return error.empty(); }
};

//- The message of a failed write of file: errno's cause and fix if known, else the detail
std::string writeError(const fs::path& file, int err, const std::string& detail)
{
    if (err) return fileErrorMessage("write", file, err) + (detail.empty() ? "" : " (" + detail + ")");
    return "cannot write " + file.string() + ": " + detail + "\ncheck the file system of "
           + file.parent_path().string();
}

//- The errno behind an MPI-IO error (its class; else errno, which the failed write left)
int mpiErrno(int rc, int err)
{
    int cls = 0;
    MPI_Error_class(rc, &cls);
    if (cls == MPI_ERR_NO_SPACE) return ENOSPC;
    if (cls == MPI_ERR_QUOTA) return EDQUOT;
    if (cls == MPI_ERR_READ_ONLY) return EROFS;
    if (cls == MPI_ERR_ACCESS) return EACCES;
    if (cls == MPI_ERR_NO_SUCH_FILE) return ENOENT;
    return err;
}

std::string mpiErrorText(int rc)
{
    char text[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(rc, text, &len);
    return std::string(text, std::size_t(len));
}

//- The cause on HDF5's error stack: the errno of the failed system call (its
//  sec2 driver's "errno = 28") or an MPI-IO error's text; the stack is cleared
void h5cause(int& err, std::string& detail)
{
    struct found { int err = 0; std::string text; } f;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, [](unsigned, const H5E_error2_t* e, void* data) -> herr_t
    {
        found& f = *static_cast<found*>(data);
        const std::string d = e->desc ? e->desc : "";
        const auto p = d.find("errno = ");
        if (p != std::string::npos && !f.err) f.err = std::atoi(d.c_str() + p + 8);
        if (!d.empty()) f.text = d;     // the innermost (last) description
        return 0;
    }, &f);
    H5Eclear2(H5E_DEFAULT);
    if (f.err) err = f.err;
    else if (f.text.find("MPI_ERR_NO_SPACE") != std::string::npos || f.text.find("space") != std::string::npos)
        err = ENOSPC;
    else if (f.text.find("READ_ONLY") != std::string::npos) err = EROFS;
    detail = f.text;
}

//- A VTKHDF file being written: every HDF5 call's result is checked, the first
//  failure kept. Nothing throws halfway: in a collective write every rank must
//  make the same HDF5 calls, also after one of them failed
struct h5out
{
    fs::path file;
    writeStatus& st;
    template<class I> I check(I rc, const char* what, const char* name = "")
    {
        if (rc < 0 && st.ok())
        {
            int err = errno;
            std::string detail;
            h5cause(err, detail);
            // the system's cause when known; else HDF5's own description
            st.fail(writeError(file, err, std::string("HDF5 failed to ") + what + (*name ? " " : "") + name
                               + (err || detail.empty() ? "" : ": " + detail)));
        }
        return rc;
    }
};

template<class T>
void writeDataset(hid_t loc, const char* name, const T* data, const rows& r, hsize_t ncomp, h5out& o)
{
    const hsize_t dims[2] = {r.N, ncomp};
    h5 space(o.check(H5Screate_simple(ncomp > 1 ? 2 : 1, dims, nullptr), "create a dataspace for", name), H5Sclose);
    h5 ds(o.check(H5Dcreate2(loc, name, h5fileType<T>(), space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                  "create dataset", name), H5Dclose);
    if (r.N*ncomp == 0) return;
    errno = 0;
    if (!r.collective) o.check(H5Dwrite(ds, h5type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write", name);
    else
    {
        const hsize_t start[2] = {r.off, 0}, count[2] = {r.n, ncomp}, mdims[2] = {std::max<hsize_t>(r.n, 1), ncomp};
        if (r.n) H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
        else H5Sselect_none(space);
        h5 mem(H5Screate_simple(ncomp > 1 ? 2 : 1, mdims, nullptr), H5Sclose);
        if (!r.n) H5Sselect_none(mem);
        h5 dxpl(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
        H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE);
        const T dummy{};
        o.check(H5Dwrite(ds, h5type<T>(), mem, space, dxpl, r.n ? data : &dummy), "write", name);
    }
}

template<class T>
void writeVector(hid_t loc, const char* name, const std::vector<T>& v, const rows& r, h5out& o)
{
    writeDataset(loc, name, v.data(), r, 1, o);
}

void writeTriple(hid_t loc, const char* name, const std::vector<double>& a, const std::vector<double>& b,
                 const std::vector<double>& c, const rows& r, h5out& o)
{
    const std::size_t n = r.n;
    std::vector<double> buf(3*n);
    for (std::size_t i = 0; i < n; ++i) { buf[3*i] = a[i]; buf[3*i + 1] = b[i]; buf[3*i + 2] = c[i]; }
    writeDataset(loc, name, buf.data(), r, 3, o);
}

void writeFixedStringAttr(hid_t loc, const char* name, const std::string& value, h5out& o)
{
    h5 type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, value.size());
    H5Tset_strpad(type, H5T_STR_NULLPAD);
    H5Tset_cset(type, H5T_CSET_ASCII);
    h5 space(H5Screate(H5S_SCALAR), H5Sclose);
    h5 attr(o.check(H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT), "create attribute", name), H5Aclose);
    o.check(H5Awrite(attr, type, value.data()), "write attribute", name);
}

//- Variable-length UTF-8 strings
hid_t stringType()
{
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
    return type;
}

void writeStringListAttr(hid_t loc, const char* name, const std::vector<std::string>& values, h5out& o)
{
    h5 type(stringType(), H5Tclose);
    const hsize_t n = values.size();
    h5 space(n ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_NULL), H5Sclose);
    h5 attr(o.check(H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT), "create attribute", name), H5Aclose);
    std::vector<const char*> ptrs;
    for (const auto& s : values) ptrs.push_back(s.c_str());
    if (n) o.check(H5Awrite(attr, type, ptrs.data()), "write attribute", name);
}

template<class T>
void writeScalarAttr(hid_t loc, const char* name, T value, h5out& o)
{
    h5 space(H5Screate(H5S_SCALAR), H5Sclose);
    h5 attr(o.check(H5Acreate2(loc, name, h5fileType<T>(), space, H5P_DEFAULT, H5P_DEFAULT), "create attribute", name),
            H5Aclose);
    o.check(H5Awrite(attr, h5type<T>(), &value), "write attribute", name);
}

void writeDoubleListAttr(hid_t loc, const char* name, const std::vector<double>& values, h5out& o)
{
    const hsize_t n = values.size();
    h5 space(n ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_NULL), H5Sclose);
    h5 attr(o.check(H5Acreate2(loc, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT), "create attribute", name),
            H5Aclose);
    if (n) o.check(H5Awrite(attr, H5T_NATIVE_DOUBLE, values.data()), "write attribute", name);
}

std::vector<double> readDoubleListAttr(hid_t loc, const char* name)
{
    std::vector<double> out;
    if (H5Aexists(loc, name) <= 0) return out;
    h5 attr(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
    h5 space(H5Aget_space(attr), H5Sclose);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    if (n <= 0) return out;
    out.resize(std::size_t(n));
    H5Aread(attr, H5T_NATIVE_DOUBLE, out.data());
    return out;
}

//- 1 + the largest id of particles [0, n): the next id when a file does not say
label idAfterLargest(const particleFields& P, std::size_t n)
{
    label next = 0;
    for (std::size_t i = 0; i < n; ++i) next = std::max<label>(next, P.id[i] + 1);
    return next;
}

//- The fix for a damaged or foreign start file
const char* const damagedFix = "run sphSetParticles again (a new start), or restart from another written time";

template<class T>
T readScalarAttr(hid_t loc, const char* name, const fs::path& file)
{
    if (H5Aexists(loc, name) <= 0)
        fatalError(msg() << "Particle file " << file << " has no attribute /sph4foam/" << name << ": it is not a "
                   "sph4foam particle file, or it is damaged: " << damagedFix, "readParticleFile");
    h5 attr(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
    h5check(attr, std::string("open attribute ") + name, file);
    T v{};
    H5Aread(attr, h5type<T>(), &v);
    return v;
}

std::vector<std::string> readStringListAttr(hid_t loc, const char* name, const fs::path& file)
{
    std::vector<std::string> out;
    if (H5Aexists(loc, name) <= 0) return out;
    h5 attr(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
    h5check(attr, std::string("open attribute ") + name, file);
    h5 space(H5Aget_space(attr), H5Sclose);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    if (n <= 0) return out;
    h5 type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
    std::vector<char*> ptrs(n, nullptr);
    H5Aread(attr, type, ptrs.data());
    for (char* p : ptrs) { out.emplace_back(p ? p : ""); }
    H5Dvlen_reclaim(type, space, H5P_DEFAULT, ptrs.data());
    return out;
}

//- Rows [r0, r1) of a dataset of 'expected' rows (r1 = -1: all of them)
template<class T>
std::vector<T> readDataset(hid_t loc, const char* name, std::size_t expected, std::size_t ncomp,
                           const fs::path& file, bool required = true, std::size_t r0 = 0,
                           std::size_t r1 = std::size_t(-1))
{
    std::vector<T> v;
    if (H5Lexists(loc, name, H5P_DEFAULT) <= 0)
    {
        if (required)
            fatalError(msg() << "Particle file " << file << " has no dataset '" << name
                       << "': it is not a sph4foam particle file, or it is damaged: " << damagedFix, "readParticleFile");
        return v;
    }
    h5 ds(H5Dopen2(loc, name, H5P_DEFAULT), H5Dclose);
    h5check(ds, std::string("open dataset ") + name, file);
    // HDF5 would convert another type silently (a float array read as ids, a
    // float32 state that no longer restarts bit for bit)
    h5 type(H5Dget_type(ds), H5Tclose);
    const bool isFloat = std::is_floating_point_v<T>;
    if (H5Tget_class(type) != (isFloat ? H5T_FLOAT : H5T_INTEGER) || (isFloat && H5Tget_size(type) != sizeof(T)))
        fatalError(msg() << "Dataset '" << name << "' in " << file << " is not of type "
                   << (isFloat ? "float64" : "integer") << " (" << (H5Tget_class(type) == H5T_FLOAT ? "float" : "integer")
                   << " of " << H5Tget_size(type) << " bytes): " << damagedFix, "readParticleFile");
    h5 space(H5Dget_space(ds), H5Sclose);
    const hssize_t n = H5Sget_simple_extent_npoints(space);
    if (std::size_t(n) != expected*ncomp)
        fatalError(msg() << "Dataset '" << name << "' in " << file << " has " << n << " values, expected "
                   << expected*ncomp << " (NumberOfPoints " << expected << " x " << ncomp << " components): "
                   << damagedFix, "readParticleFile");
    if (r1 == std::size_t(-1) || (r0 == 0 && r1 == expected))
    {
        v.resize(n);
        if (n > 0 && H5Dread(ds, h5type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
            fatalError(msg() << "HDF5 failed to read '" << name << "' from " << file, "readParticleFile");
        return v;
    }
    const std::size_t m = r1 - r0;
    v.resize(m*ncomp);
    if (m == 0) return v;
    const int rank = H5Sget_simple_extent_ndims(space);
    const hsize_t start[2] = {r0, 0}, count[2] = {m, ncomp};
    H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
    h5 mem(H5Screate_simple(rank, count, nullptr), H5Sclose);
    if (H5Dread(ds, h5type<T>(), mem, space, H5P_DEFAULT, v.data()) < 0)
        fatalError(msg() << "HDF5 failed to read '" << name << "' from " << file, "readParticleFile");
    return v;
}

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

// ------------------------------------------------------------ VTKHDF

void writeVTKHDF(const fs::path& file, particleFields& P, const particleFileMeta& meta, bool collective,
                 writeStatus& st)
{
    h5out o{file, st};
    const std::size_t n = P.nOwned;
    rows r = rows::whole(n);
    h5 fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    if (collective)
    {
        // one file from all ranks, each its rows in rank order (MPI-IO)
        r.off = hsize_t(Pstream::exscanSum((long long)n));
        r.N = hsize_t(Pstream::reduceSum((long long)n));
        r.collective = true;
        H5Pset_fapl_mpio(fapl, MPI_COMM_WORLD, MPI_INFO_NULL);
        H5Pset_all_coll_metadata_ops(fapl, true);
        H5Pset_coll_metadata_write(fapl, true);
    }
    const bool last = !collective || Pstream::myProcNo() == Pstream::nProcs() - 1;
    errno = 0;
    h5 f(o.check(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), "create the file"), nullptr);
    {
        h5 root(o.check(H5Gcreate2(f, "VTKHDF", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group", "VTKHDF"),
                H5Gclose);
        const std::int64_t version[2] = {1, 0};
        {
            const hsize_t two = 2;
            h5 space(H5Screate_simple(1, &two, nullptr), H5Sclose);
            h5 attr(o.check(H5Acreate2(root, "Version", H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT),
                            "create attribute", "Version"), H5Aclose);
            o.check(H5Awrite(attr, H5T_NATIVE_INT64, version), "write attribute", "Version");
        }
        writeFixedStringAttr(root, "Type", "UnstructuredGrid", o);

        const std::int64_t nn = std::int64_t(r.N);
        writeDataset(root, "NumberOfPoints", &nn, r.single(), 1, o);
        writeDataset(root, "NumberOfCells", &nn, r.single(), 1, o);
        writeDataset(root, "NumberOfConnectivityIds", &nn, r.single(), 1, o);
        writeTriple(root, "Points", P.x, P.y, P.z, r, o);
        {
            std::vector<std::int64_t> conn(n), offs(n + 1);
            for (std::size_t i = 0; i < n; ++i) { conn[i] = std::int64_t(r.off + i); offs[i] = std::int64_t(r.off + i); }
            offs[n] = nn;
            writeVector(root, "Connectivity", conn, r, o);
            // N + 1 offsets: the last rank writes the final one
            writeVector(root, "Offsets", offs, rows{r.off, r.n + (last ? 1 : 0), r.N + 1, r.collective}, o);
            std::vector<std::uint8_t> types(n, 1);   // VTK_VERTEX
            writeVector(root, "Types", types, r, o);
        }
        {
            h5 pd(o.check(H5Gcreate2(root, "PointData", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group",
                          "PointData"), H5Gclose);
            writeVector(pd, "id", P.id, r, o);
            writeVector(pd, "kind", P.kind, r, o);
            writeVector(pd, "phase", P.phase, r, o);
            writeVector(pd, "patch", P.patch, r, o);
            writeTriple(pd, "U", P.ux, P.uy, P.uz, r, o);
            writeTriple(pd, "acceleration", P.ax, P.ay, P.az, r, o);
            writeVector(pd, "rho", P.rho, r, o);
            writeVector(pd, "p", P.p, r, o);
            writeVector(pd, "mass", P.m, r, o);
            writeVector(pd, "volume", P.V, r, o);
            writeVector(pd, "drho", P.drho, r, o);
        }
        {
            h5 fd(o.check(H5Gcreate2(root, "FieldData", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group",
                          "FieldData"), H5Gclose);
            writeDataset(fd, "time", &meta.time, r.single(), 1, o);
            writeDataset(fd, "timeIndex", &meta.timeIndex, r.single(), 1, o);
        }
        {
            h5 g(o.check(H5Gcreate2(f, "sph4foam", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group", "sph4foam"),
                 H5Gclose);
            writeStringListAttr(g, "phases", meta.phases, o);
            writeStringListAttr(g, "patches", meta.patches, o);
            writeScalarAttr<std::int32_t>(g, "dimension", meta.dimension, o);
            writeScalarAttr<double>(g, "dx", meta.dx, o);
            writeScalarAttr<std::int32_t>(g, "evaluated", meta.evaluated ? 1 : 0, o);
            writeScalarAttr<double>(g, "time", meta.time, o);
            writeScalarAttr<std::int64_t>(g, "timeIndex", meta.timeIndex, o);
            label nextId = meta.nextId >= 0 ? meta.nextId : idAfterLargest(P, P.nOwned);
            if (collective) nextId = label(Pstream::reduceMax(double(nextId)));
            writeScalarAttr<std::int64_t>(g, "nextId", nextId, o);
            writeDoubleListAttr(g, "boundaryState", meta.boundaryState, o);
            if (meta.processor >= 0)
            {
                writeScalarAttr<std::int32_t>(g, "processor", meta.processor, o);
                writeScalarAttr<std::int32_t>(g, "nProcessors", meta.nProcessors, o);
                writeDoubleListAttr(g, "subdomain", meta.subdomain, o);
                if (meta.nTotal >= 0) writeScalarAttr<std::int64_t>(g, "nTotal", meta.nTotal, o);
            }
        }
    }
    // the data reach the file at the flush and the close: both checked
    errno = 0;
    if (f.id >= 0) o.check(H5Fflush(f, H5F_SCOPE_GLOBAL), "flush the file");
    if (f.id >= 0) o.check(H5Fclose(f.id), "close the file");
    f.id = -1;
}

// ------------------------------------------------------------ VTP (XML, raw appended)

//- The file's size when complete (checked before the time is committed)
std::uint64_t writeVTP(const fs::path& file, particleFields& P, const particleFileMeta& meta, bool collective,
                       writeStatus& st)
{
    const std::size_t n = P.nOwned;
    // a collective file: this rank's rows [off, off + n) of N
    const std::uint64_t off = collective ? std::uint64_t(Pstream::exscanSum((long long)n)) : 0;
    const std::uint64_t N = collective ? std::uint64_t(Pstream::reduceSum((long long)n)) : n;
    struct array { std::string name, type; int ncomp; std::vector<char> bytes; std::size_t elem; };
    std::vector<array> pointData;
    auto addScalar = [&](const std::string& name, const std::vector<double>& v)
    {
        array a{name, "Float64", 1, std::vector<char>(n*sizeof(double)), sizeof(double)};
        std::memcpy(a.bytes.data(), v.data(), n*sizeof(double));
        pointData.push_back(std::move(a));
    };
    auto addInt = [&](const std::string& name, const auto& v, const char* type)
    {
        using T = typename std::decay_t<decltype(v)>::value_type;
        array a{name, type, 1, std::vector<char>(n*sizeof(T)), sizeof(T)};
        std::memcpy(a.bytes.data(), v.data(), n*sizeof(T));
        pointData.push_back(std::move(a));
    };
    auto addTriple = [&](const std::string& name, const std::vector<double>& x, const std::vector<double>& y,
                         const std::vector<double>& z)
    {
        array a{name, "Float64", 3, std::vector<char>(3*n*sizeof(double)), sizeof(double)};
        double* d = reinterpret_cast<double*>(a.bytes.data());
        for (std::size_t i = 0; i < n; ++i) { d[3*i] = x[i]; d[3*i + 1] = y[i]; d[3*i + 2] = z[i]; }
        pointData.push_back(std::move(a));
    };
    addInt("id", P.id, "Int64");
    addInt("kind", P.kind, "Int32");
    addInt("phase", P.phase, "Int32");
    addInt("patch", P.patch, "Int32");
    addTriple("U", P.ux, P.uy, P.uz);
    addTriple("acceleration", P.ax, P.ay, P.az);
    addScalar("rho", P.rho);
    addScalar("p", P.p);
    addScalar("mass", P.m);
    addScalar("volume", P.V);
    addScalar("drho", P.drho);

    array points{"Points", "Float64", 3, {}, sizeof(double)};
    {
        std::vector<double> tmp(3*n);
        for (std::size_t i = 0; i < n; ++i) { tmp[3*i] = P.x[i]; tmp[3*i + 1] = P.y[i]; tmp[3*i + 2] = P.z[i]; }
        points.bytes.resize(tmp.size()*sizeof(double));
        std::memcpy(points.bytes.data(), tmp.data(), points.bytes.size());
    }
    array conn{"connectivity", "Int64", 1, std::vector<char>(n*8), 8}, offs{"offsets", "Int64", 1, std::vector<char>(n*8), 8};
    {
        std::int64_t* c = reinterpret_cast<std::int64_t*>(conn.bytes.data());
        std::int64_t* o = reinterpret_cast<std::int64_t*>(offs.bytes.data());
        for (std::size_t i = 0; i < n; ++i) { c[i] = std::int64_t(off + i); o[i] = std::int64_t(off + i + 1); }
    }

    // the global size of an array (all ranks' rows), and its bytes per row
    auto globalBytes = [&](const array& a) { return N*std::uint64_t(a.ncomp*a.elem); };

    std::ostringstream xml;
    std::uint64_t offset = 0;
    auto header = [&](const array& a)
    {
        xml << "        <DataArray type=\"" << a.type << "\" Name=\"" << a.name << "\" NumberOfComponents=\""
            << a.ncomp << "\" format=\"appended\" offset=\"" << offset << "\"/>\n";
        offset += sizeof(std::uint64_t) + globalBytes(a);
    };
    xml << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
        << "  <PolyData>\n";
    {
        // the .hdf's field data, VTK's TimeValue (what readers take the time from),
        // and the phase names (the phase array's indices), inline in ASCII
        std::ostringstream fd;
        fd.precision(17);
        fd << "    <FieldData>\n"
           << "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">"
           << meta.time << "</DataArray>\n"
           << "      <DataArray type=\"Float64\" Name=\"time\" NumberOfTuples=\"1\" format=\"ascii\">"
           << meta.time << "</DataArray>\n"
           << "      <DataArray type=\"Int64\" Name=\"timeIndex\" NumberOfTuples=\"1\" format=\"ascii\">"
           << meta.timeIndex << "</DataArray>\n";
        if (!meta.phases.empty())
        {
            // a VTK string array in ASCII: each string's character codes, 0-terminated
            fd << "      <DataArray type=\"String\" Name=\"phases\" NumberOfTuples=\"" << meta.phases.size()
               << "\" format=\"ascii\">";
            for (const auto& ph : meta.phases)
            {
                for (unsigned char c : ph) fd << int(c) << " ";
                fd << "0 ";
            }
            fd << "</DataArray>\n";
        }
        fd << "    </FieldData>\n";
        xml << fd.str();
    }
    xml << "    <Piece NumberOfPoints=\"" << N << "\" NumberOfVerts=\"" << N
        << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
        << "      <PointData>\n";
    for (const auto& a : pointData) header(a);
    xml << "      </PointData>\n      <Points>\n";
    header(points);
    xml << "      </Points>\n      <Verts>\n";
    header(conn);
    header(offs);
    xml << "      </Verts>\n    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _";
    const std::string footer = "\n  </AppendedData>\n</VTKFile>\n";

    const std::string head = xml.str();
    std::uint64_t total = head.size() + footer.size();
    for (const auto& a : pointData) total += sizeof(std::uint64_t) + globalBytes(a);
    for (const array* a : {&points, &conn, &offs}) total += sizeof(std::uint64_t) + globalBytes(*a);

    if (collective)
    {
        // the serial file's bytes exactly: the master writes the XML, each array's
        // length and the footer, every rank its rows of each array (MPI-IO). Every
        // MPI call is checked; none throws halfway (MPI_File_close is collective)
        auto mpiFail = [&](int rc, const char* what)
        {
            const int err = mpiErrno(rc, errno);
            st.fail(writeError(file, err, std::string(what) + ": " + mpiErrorText(rc)));
        };
        MPI_File fh;
        errno = 0;
        int rc = MPI_File_open(MPI_COMM_WORLD, file.c_str(), MPI_MODE_CREATE | MPI_MODE_WRONLY, MPI_INFO_NULL, &fh);
        if (rc != MPI_SUCCESS)
        {
            mpiFail(rc, "MPI_File_open");
            return total;
        }
        if ((rc = MPI_File_set_size(fh, 0)) != MPI_SUCCESS) mpiFail(rc, "MPI_File_set_size");
        auto put = [&](std::uint64_t at, const void* data, std::size_t bytes)
        {
            // in pieces of at most 1 GiB (MPI counts are int); a short write is a failure
            const char* c = static_cast<const char*>(data);
            for (std::size_t done = 0; done < bytes && st.ok();)
            {
                const std::size_t k = std::min<std::size_t>(bytes - done, std::size_t(1) << 30);
                MPI_Status status;
                errno = 0;
                const int w = MPI_File_write_at(fh, MPI_Offset(at + done), c + done, int(k), MPI_BYTE, &status);
                int count = 0;
                if (w == MPI_SUCCESS) MPI_Get_count(&status, MPI_BYTE, &count);
                if (w != MPI_SUCCESS) mpiFail(w, "MPI_File_write_at");
                else if (std::size_t(count) != k)
                    st.fail(writeError(file, errno ? errno : ENOSPC, msg() << "MPI_File_write_at wrote " << count
                                       << " of " << k << " bytes"));
                done += k;
            }
        };
        std::uint64_t base = head.size();
        if (Pstream::master()) put(0, head.data(), head.size());
        auto raw = [&](const array& a)
        {
            const std::uint64_t nb = globalBytes(a), row = nb/std::max<std::uint64_t>(N, 1);
            if (Pstream::master()) put(base, &nb, sizeof(nb));
            put(base + sizeof(nb) + off*row, a.bytes.data(), a.bytes.size());
            base += sizeof(nb) + nb;
        };
        for (const auto& a : pointData) raw(a);
        raw(points);
        raw(conn);
        raw(offs);
        if (Pstream::master()) put(base, footer.data(), footer.size());
        errno = 0;
        if ((rc = MPI_File_close(&fh)) != MPI_SUCCESS) mpiFail(rc, "MPI_File_close");
        return total;
    }

    errno = 0;
    std::ofstream os(file, std::ios::binary);
    if (!os)
    {
        st.fail(writeError(file, errno, "open"));
        return total;
    }
    os.write(head.data(), head.size());
    auto raw = [&](const array& a)
    {
        const std::uint64_t nb = a.bytes.size();
        os.write(reinterpret_cast<const char*>(&nb), sizeof(nb));
        os.write(a.bytes.data(), nb);
    };
    for (const auto& a : pointData) raw(a);
    raw(points);
    raw(conn);
    raw(offs);
    os << footer;
    os.close();
    if (!os) st.fail(writeError(file, errno, "write"));
    return total;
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

void readParticleFile(const fs::path& file, particleFields& P, particleFileMeta& meta, std::size_t part,
                      std::size_t nParts)
{
    if (!fs::exists(file))
        fatalError("Cannot open particle file " + file.string() + ": run sphSetParticles first, or check "
                   "the start time", "readParticleFile");
    h5init();
    h5 f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    h5check(f, "open file (damaged or not HDF5)", file);
    h5 root(H5Gopen2(f, "VTKHDF", H5P_DEFAULT), H5Gclose);
    h5check(root, "open group /VTKHDF", file);
    const auto np = readDataset<std::int64_t>(root, "NumberOfPoints", 1, 1, file);
    const std::size_t N = std::size_t(np[0]);
    // this part's rows
    const std::size_t r0 = N*part/nParts, r1 = N*(part + 1)/nParts, n = r1 - r0;
    P.resize(n);
    P.nOwned = n;
    const auto pts = readDataset<double>(root, "Points", N, 3, file, true, r0, r1);
    for (std::size_t i = 0; i < n; ++i) { P.x[i] = pts[3*i]; P.y[i] = pts[3*i + 1]; P.z[i] = pts[3*i + 2]; }
    h5 pd(H5Gopen2(root, "PointData", H5P_DEFAULT), H5Gclose);
    h5check(pd, "open group /VTKHDF/PointData", file);
    P.id = readDataset<std::int64_t>(pd, "id", N, 1, file, true, r0, r1);
    P.kind = readDataset<std::int32_t>(pd, "kind", N, 1, file, true, r0, r1);
    P.phase = readDataset<std::int32_t>(pd, "phase", N, 1, file, true, r0, r1);
    P.patch = readDataset<std::int32_t>(pd, "patch", N, 1, file, true, r0, r1);
    auto split = [&](const char* name, std::vector<double>& a, std::vector<double>& b, std::vector<double>& c)
    {
        const auto v = readDataset<double>(pd, name, N, 3, file, true, r0, r1);
        for (std::size_t i = 0; i < n; ++i) { a[i] = v[3*i]; b[i] = v[3*i + 1]; c[i] = v[3*i + 2]; }
    };
    split("U", P.ux, P.uy, P.uz);
    split("acceleration", P.ax, P.ay, P.az);
    P.rho = readDataset<double>(pd, "rho", N, 1, file, true, r0, r1);
    P.p = readDataset<double>(pd, "p", N, 1, file, true, r0, r1);
    P.m = readDataset<double>(pd, "mass", N, 1, file, true, r0, r1);
    P.V = readDataset<double>(pd, "volume", N, 1, file, true, r0, r1);
    P.drho = readDataset<double>(pd, "drho", N, 1, file, true, r0, r1);
    P.resize(n);   // work fields to size

    h5 g(H5Gopen2(f, "sph4foam", H5P_DEFAULT), H5Gclose);
    h5check(g, "open group /sph4foam", file);
    meta.phases = readStringListAttr(g, "phases", file);
    meta.patches = readStringListAttr(g, "patches", file);
    meta.dimension = readScalarAttr<std::int32_t>(g, "dimension", file);
    meta.dx = readScalarAttr<double>(g, "dx", file);
    meta.evaluated = readScalarAttr<std::int32_t>(g, "evaluated", file) != 0;
    meta.time = readScalarAttr<double>(g, "time", file);
    meta.timeIndex = readScalarAttr<std::int64_t>(g, "timeIndex", file);
    meta.nextId = H5Aexists(g, "nextId") > 0 ? label(readScalarAttr<std::int64_t>(g, "nextId", file))
                                              : idAfterLargest(P, P.size());
    meta.boundaryState = readDoubleListAttr(g, "boundaryState");
    meta.processor = H5Aexists(g, "processor") > 0 ? readScalarAttr<std::int32_t>(g, "processor", file) : -1;
    meta.nProcessors = H5Aexists(g, "nProcessors") > 0 ? readScalarAttr<std::int32_t>(g, "nProcessors", file) : 0;
    meta.subdomain = readDoubleListAttr(g, "subdomain");
    meta.nTotal = H5Aexists(g, "nTotal") > 0 ? label(readScalarAttr<std::int64_t>(g, "nTotal", file)) : -1;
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
    for (const auto& path : entries)
    {
        const std::string name = path.filename().string();
        if (name.size() < 2 || name[0] != '.') continue;
        const auto posOld = name.rfind(".old");
        const auto posTmp = name.rfind(".tmp");
        if (posOld != std::string::npos && posOld > 0 && fs::is_directory(path))
        {
            const fs::path target = caseDir / name.substr(1, posOld - 1);
            if (!fs::exists(target)) fs::rename(path, target, ec);
            else fs::remove_all(path, ec);
            n += !ec;
        }
        else if (posTmp != std::string::npos)
        {
            fs::remove_all(path, ec);
            n += !ec;
        }
    }
    if (n) writeSeriesIndices(caseDir);
    return n;
}

} // namespace sph
