/*---------------------------------------------------------------------------*\
  sph4foam: the VTK XML PolyData particle file (particles.vtp, raw appended
  binary): its writer, serial (ofstream) or collective (all ranks into one file
  with MPI-IO, the serial file's bytes exactly). The file's layout: particleIO.H.
\*---------------------------------------------------------------------------*/
#include "particleIOInternal.H"
#include "Pstream.H"

#include <mpi.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <type_traits>
#include <vector>

namespace sph
{

using namespace particleIOInternal;

namespace
{

// ------------------------------------------------------------ MPI-IO errors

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

} // namespace

// ------------------------------------------------------------ VTP (XML, raw appended)

namespace particleIOInternal
{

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

} // namespace particleIOInternal

} // namespace sph
