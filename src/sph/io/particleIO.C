#include "particleIO.H"
#include "error.H"
#include "Pstream.H"

#include <mpi.h>
#include <hdf5.h>

#include <algorithm>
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

template<class T>
void writeDataset(hid_t loc, const char* name, const T* data, const rows& r, hsize_t ncomp, const fs::path& file)
{
    const hsize_t dims[2] = {r.N, ncomp};
    h5 space(H5Screate_simple(ncomp > 1 ? 2 : 1, dims, nullptr), H5Sclose);
    h5 ds(H5Dcreate2(loc, name, h5fileType<T>(), space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
    h5check(ds, std::string("create dataset ") + name, file);
    if (r.N*ncomp == 0) return;
    herr_t rc;
    if (!r.collective) rc = H5Dwrite(ds, h5type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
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
        rc = H5Dwrite(ds, h5type<T>(), mem, space, dxpl, r.n ? data : &dummy);
    }
    if (rc < 0) fatalError(std::string("HDF5 failed to write ") + name + " in " + file.string(), "particleIO");
}

template<class T>
void writeVector(hid_t loc, const char* name, const std::vector<T>& v, const rows& r, const fs::path& file)
{
    writeDataset(loc, name, v.data(), r, 1, file);
}

void writeTriple(hid_t loc, const char* name, const std::vector<double>& a, const std::vector<double>& b,
                 const std::vector<double>& c, const rows& r, const fs::path& file)
{
    const std::size_t n = r.n;
    std::vector<double> buf(3*n);
    for (std::size_t i = 0; i < n; ++i) { buf[3*i] = a[i]; buf[3*i + 1] = b[i]; buf[3*i + 2] = c[i]; }
    writeDataset(loc, name, buf.data(), r, 3, file);
}

void writeFixedStringAttr(hid_t loc, const char* name, const std::string& value)
{
    h5 type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, value.size());
    H5Tset_strpad(type, H5T_STR_NULLPAD);
    H5Tset_cset(type, H5T_CSET_ASCII);
    h5 space(H5Screate(H5S_SCALAR), H5Sclose);
    h5 attr(H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    H5Awrite(attr, type, value.data());
}

void writeStringListAttr(hid_t loc, const char* name, const std::vector<std::string>& values)
{
    h5 type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
    const hsize_t n = values.size();
    h5 space(n ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_NULL), H5Sclose);
    h5 attr(H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    std::vector<const char*> ptrs;
    for (const auto& s : values) ptrs.push_back(s.c_str());
    if (n) H5Awrite(attr, type, ptrs.data());
}

template<class T>
void writeScalarAttr(hid_t loc, const char* name, T value)
{
    h5 space(H5Screate(H5S_SCALAR), H5Sclose);
    h5 attr(H5Acreate2(loc, name, h5fileType<T>(), space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    H5Awrite(attr, h5type<T>(), &value);
}

void writeDoubleListAttr(hid_t loc, const char* name, const std::vector<double>& values)
{
    const hsize_t n = values.size();
    h5 space(n ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_NULL), H5Sclose);
    h5 attr(H5Acreate2(loc, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (n) H5Awrite(attr, H5T_NATIVE_DOUBLE, values.data());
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

void writeVTKHDF(const fs::path& file, particleFields& P, const particleFileMeta& meta, bool collective)
{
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
    h5 f(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), H5Fclose);
    h5check(f, "create file", file);

    h5 root(H5Gcreate2(f, "VTKHDF", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    const std::int64_t version[2] = {1, 0};
    {
        const hsize_t two = 2;
        h5 space(H5Screate_simple(1, &two, nullptr), H5Sclose);
        h5 attr(H5Acreate2(root, "Version", H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
        H5Awrite(attr, H5T_NATIVE_INT64, version);
    }
    writeFixedStringAttr(root, "Type", "UnstructuredGrid");

    const std::int64_t nn = std::int64_t(r.N);
    writeDataset(root, "NumberOfPoints", &nn, r.single(), 1, file);
    writeDataset(root, "NumberOfCells", &nn, r.single(), 1, file);
    writeDataset(root, "NumberOfConnectivityIds", &nn, r.single(), 1, file);
    writeTriple(root, "Points", P.x, P.y, P.z, r, file);
    {
        std::vector<std::int64_t> conn(n), offs(n + 1);
        for (std::size_t i = 0; i < n; ++i) { conn[i] = std::int64_t(r.off + i); offs[i] = std::int64_t(r.off + i); }
        offs[n] = nn;
        writeVector(root, "Connectivity", conn, r, file);
        // N + 1 offsets: the last rank writes the final one
        writeVector(root, "Offsets", offs, rows{r.off, r.n + (last ? 1 : 0), r.N + 1, r.collective}, file);
        std::vector<std::uint8_t> types(n, 1);   // VTK_VERTEX
        writeVector(root, "Types", types, r, file);
    }
    {
        h5 pd(H5Gcreate2(root, "PointData", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
        writeVector(pd, "id", P.id, r, file);
        writeVector(pd, "kind", P.kind, r, file);
        writeVector(pd, "phase", P.phase, r, file);
        writeVector(pd, "patch", P.patch, r, file);
        writeTriple(pd, "U", P.ux, P.uy, P.uz, r, file);
        writeTriple(pd, "acceleration", P.ax, P.ay, P.az, r, file);
        writeVector(pd, "rho", P.rho, r, file);
        writeVector(pd, "p", P.p, r, file);
        writeVector(pd, "mass", P.m, r, file);
        writeVector(pd, "volume", P.V, r, file);
        writeVector(pd, "drho", P.drho, r, file);
    }
    {
        h5 fd(H5Gcreate2(root, "FieldData", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
        writeDataset(fd, "time", &meta.time, r.single(), 1, file);
        writeDataset(fd, "timeIndex", &meta.timeIndex, r.single(), 1, file);
    }
    {
        h5 g(H5Gcreate2(f, "sph4foam", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
        writeStringListAttr(g, "phases", meta.phases);
        writeStringListAttr(g, "patches", meta.patches);
        writeScalarAttr<std::int32_t>(g, "dimension", meta.dimension);
        writeScalarAttr<double>(g, "dx", meta.dx);
        writeScalarAttr<std::int32_t>(g, "evaluated", meta.evaluated ? 1 : 0);
        writeScalarAttr<double>(g, "time", meta.time);
        writeScalarAttr<std::int64_t>(g, "timeIndex", meta.timeIndex);
        label nextId = meta.nextId >= 0 ? meta.nextId : idAfterLargest(P, P.nOwned);
        if (collective) nextId = label(Pstream::reduceMax(double(nextId)));
        writeScalarAttr<std::int64_t>(g, "nextId", nextId);
        writeDoubleListAttr(g, "boundaryState", meta.boundaryState);
        if (meta.processor >= 0)
        {
            writeScalarAttr<std::int32_t>(g, "processor", meta.processor);
            writeScalarAttr<std::int32_t>(g, "nProcessors", meta.nProcessors);
            writeDoubleListAttr(g, "subdomain", meta.subdomain);
        }
    }
    H5Fflush(f, H5F_SCOPE_GLOBAL);
}

// ------------------------------------------------------------ VTP (XML, raw appended)

void writeVTP(const fs::path& file, particleFields& P, bool collective)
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
        << "  <PolyData>\n"
        << "    <Piece NumberOfPoints=\"" << N << "\" NumberOfVerts=\"" << N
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

    if (collective)
    {
        // the serial file's bytes exactly: the master writes the XML, each array's
        // length and the footer, every rank its rows of each array (MPI-IO)
        MPI_File fh;
        if (MPI_File_open(MPI_COMM_WORLD, file.c_str(), MPI_MODE_CREATE | MPI_MODE_WRONLY, MPI_INFO_NULL, &fh)
            != MPI_SUCCESS)
            fatalError("Cannot write " + file.string() + " (MPI-IO)", "writeVTP");
        MPI_File_set_size(fh, 0);
        const std::string head = xml.str();
        bool ok = true;
        auto put = [&](std::uint64_t at, const void* data, std::size_t bytes)
        {
            // in pieces of at most 1 GiB (MPI counts are int)
            const char* c = static_cast<const char*>(data);
            for (std::size_t done = 0; done < bytes && ok;)
            {
                const std::size_t k = std::min<std::size_t>(bytes - done, std::size_t(1) << 30);
                MPI_Status st;
                ok = MPI_File_write_at(fh, MPI_Offset(at + done), c + done, int(k), MPI_BYTE, &st) == MPI_SUCCESS;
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
        MPI_File_close(&fh);
        if (Pstream::reduceMin(ok ? 1.0 : 0.0) < 1) fatalError("Failed writing " + file.string() + " (disk full?)", "writeVTP");
        return;
    }

    std::ofstream os(file, std::ios::binary);
    if (!os) fatalError("Cannot write " + file.string(), "writeVTP");
    const std::string head = xml.str();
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
    if (!os) fatalError("Failed writing " + file.string() + " (disk full?)", "writeVTP");
}

bool parseTimeName(const std::string& name, scalar& t)
{
    if (name.empty() || name[0] == '.') return false;
    char* end = nullptr;
    t = std::strtod(name.c_str(), &end);
    return end && *end == '\0';
}

} // namespace

void writeParticleFiles(const fs::path& dir, particleFields& P, const particleFileMeta& meta, bool vtkhdf, bool vtp,
                        bool collective)
{
    // The restart state must always be written
    (void)vtkhdf;
    writeVTKHDF(dir / "particles.hdf", P, meta, collective);
    if (Pstream::master() || !collective) fsyncPath(dir / "particles.hdf");
    if (vtp)
    {
        writeVTP(dir / "particles.vtp", P, collective);
        if (Pstream::master() || !collective) fsyncPath(dir / "particles.vtp");
    }
}

void readParticleFile(const fs::path& file, particleFields& P, particleFileMeta& meta, std::size_t part,
                      std::size_t nParts)
{
    if (!fs::exists(file))
        fatalError("Cannot open particle file " + file.string() + ": run sphSetParticles first, or check "
                   "the start time", "readParticleFile");
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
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
}

void writeTimeDirectory(const fs::path& caseDir, const std::string& timeName, particleFields& P,
                        const particleFileMeta& meta, bool vtkhdf, bool vtp, bool collective)
{
    // a collective write: the master prepares the hidden directory (its pid names
    // it), all ranks write into it, the master renames it
    const std::string pid = collective ? Pstream::broadcast(std::to_string(::getpid())) : std::to_string(::getpid());
    const fs::path tmp = caseDir / ("." + timeName + ".tmp" + pid);
    const fs::path target = caseDir / timeName;
    std::error_code ec;
    if (!collective || Pstream::master())
    {
        fs::remove_all(tmp, ec);
        fs::create_directories(tmp);
        // keep any other files the user put in an existing time directory
        if (fs::is_directory(target))
            for (const auto& e : fs::directory_iterator(target))
            {
                const auto fn = e.path().filename().string();
                if (fn != "particles.hdf" && fn != "particles.vtp") fs::copy(e.path(), tmp / fn, fs::copy_options::recursive);
            }
    }
    if (collective) Pstream::barrier();
    writeParticleFiles(tmp, P, meta, vtkhdf, vtp, collective);
    if (collective)
    {
        Pstream::barrier();
        if (!Pstream::master()) { Pstream::barrier(); return; }
    }
    fsyncPath(tmp);
    if (fs::exists(target))
    {
        const fs::path old = caseDir / ("." + timeName + ".old" + pid);
        fs::remove_all(old, ec);
        fs::rename(target, old);
        fs::rename(tmp, target);
        fs::remove_all(old, ec);
    }
    else fs::rename(tmp, target);
    fsyncPath(caseDir);
    if (collective) Pstream::barrier();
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
    const fs::path tmp = file.parent_path() / ("." + file.filename().string() + ".tmp" + std::to_string(::getpid()));
    {
        std::ofstream os(tmp);
        os << text;
        os.close();
        if (!os) fatalError("Cannot write " + tmp.string(), "writeFileAtomic");
    }
    fsyncPath(tmp);
    fs::rename(tmp, file);
}

void writeSeriesIndices(const fs::path& caseDir)
{
    const auto times = listTimes(caseDir);
    std::ostringstream js, pvd;
    js.precision(17);
    pvd.precision(17);
    js << "{\n  \"file-series-version\" : \"1.0\",\n  \"files\" : [\n";
    pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
        << "  <Collection>\n";
    bool first = true;
    for (const auto& [t, name] : times)
    {
        js << (first ? "" : ",\n") << "    { \"name\" : \"" << name << "/particles.hdf\", \"time\" : " << t << " }";
        first = false;
        if (fs::exists(caseDir / name / "particles.vtp"))
            pvd << "    <DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << name << "/particles.vtp\"/>\n";
    }
    js << "\n  ]\n}\n";
    pvd << "  </Collection>\n</VTKFile>\n";
    writeFileAtomic(caseDir / "particles.hdf.series", js.str());
    writeFileAtomic(caseDir / "particles.pvd", pvd.str());
}

int removeIncompleteWrites(const fs::path& caseDir)
{
    // ".<time>.tmp<pid>": an interrupted write, never complete: remove.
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
            ++n;
        }
        else if (posTmp != std::string::npos)
        {
            fs::remove_all(path, ec);
            ++n;
        }
    }
    return n;
}

} // namespace sph
