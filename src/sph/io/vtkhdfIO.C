/*---------------------------------------------------------------------------*\
  sph4foam: the VTKHDF particle file (particles.hdf, HDF5): its writer, serial
  or collective (all ranks into one file with parallel HDF5), and its reader
  (readParticleFile, also of one part of the rows for a parallel start).
  The file's layout: particleIO.H.
\*---------------------------------------------------------------------------*/
#include "particleIOInternal.H"
#include "Pstream.H"

#include <mpi.h>
#include <hdf5.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <type_traits>
#include <vector>

namespace sph
{

using namespace particleIOInternal;

namespace
{

// ------------------------------------------------------------ HDF5 helpers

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

} // namespace

// ------------------------------------------------------------ VTKHDF

namespace particleIOInternal
{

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

} // namespace particleIOInternal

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

} // namespace sph
