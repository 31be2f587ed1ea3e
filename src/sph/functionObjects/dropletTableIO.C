// The droplet table's HDF5 file (layout: droplets.H), written atomically
#include "droplets.H"
#include "error.H"

#include <hdf5.h>

#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace sph
{

namespace fs = std::filesystem;

namespace
{

//- An HDF5 handle closed at the end of its scope
struct h5handle
{
    hid_t id;
    herr_t (*close)(hid_t);
    ~h5handle() { if (id >= 0) close(id); }
    operator hid_t() const { return id; }
};

//- The datasets of one file; the first failure is kept (checked once at the end)
struct tableWriter
{
    hid_t file;
    bool ok = true;

    void dataset(const char* name, hid_t fileType, hid_t memType, const void* data, hsize_t n, hsize_t ncomp = 1)
    {
        const hsize_t dims[2] = {n, ncomp};
        h5handle space{H5Screate_simple(ncomp > 1 ? 2 : 1, dims, nullptr), H5Sclose};
        // no modification times in the file: the same table is the same bytes
        h5handle dcpl{H5Pcreate(H5P_DATASET_CREATE), H5Pclose};
        H5Pset_obj_track_times(dcpl, 0);
        h5handle ds{H5Dcreate2(file, name, fileType, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose};
        if (space < 0 || ds < 0) { ok = false; return; }
        if (n*ncomp > 0 && H5Dwrite(ds, memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) ok = false;
    }
    void doubles(const char* name, const std::vector<double>& v, hsize_t ncomp = 1)
    {
        dataset(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), v.size()/ncomp, ncomp);
    }
    void labels(const char* name, const std::vector<label>& v)
    {
        dataset(name, H5T_STD_I64LE, H5T_NATIVE_INT64, v.data(), v.size());
    }
    void strings(const char* name, const std::string& chars, std::size_t width)
    {
        h5handle type{H5Tcopy(H5T_C_S1), H5Tclose};
        H5Tset_size(type, width);
        H5Tset_strpad(type, H5T_STR_NULLPAD);
        dataset(name, type, type, chars.data(), chars.size()/width);
    }
};

} // namespace

void writeDropletTable(const fs::path& file, const runState& s, const dropletOptions& o, const dropletFrame& f)
{
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);    // errors become our message, not HDF5-DIAG
    fs::create_directories(file.parent_path());
    const fs::path tmp = file.parent_path() / ("." + file.filename().string() + ".tmp" + std::to_string(getpid()));
    const std::size_t n = f.rows.size();
    std::vector<label> nParticles(n), offsets(n + 1, 0), ids;
    std::vector<double> volume(n), diameter(n), centre(3*n), velocity(3*n), sphericity(n);
    std::vector<std::uint8_t> touches(n), wraps(n);
    std::string keys;
    for (std::size_t k = 0; k < n; ++k)
    {
        const dropletRow& r = f.rows[k];
        nParticles[k] = r.n;
        offsets[k + 1] = offsets[k] + r.n;
        ids.insert(ids.end(), r.ids.begin(), r.ids.end());
        volume[k] = r.V;
        diameter[k] = r.d;
        sphericity[k] = r.sphericity;
        for (int c = 0; c < 3; ++c) { centre[3*k + c] = r.centre[c]; velocity[3*k + c] = r.U[c]; }
        touches[k] = r.touches;
        wraps[k] = r.wrapsPeriod;
        keys.append(r.key.data(), r.key.size());
    }
    bool ok = false;
    {
        h5handle h{H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose};
        if (h >= 0)
        {
            tableWriter w{h};
            w.doubles("time", {s.time});
            w.labels("timeIndex", {s.timeIndex});
            w.strings("key", keys, 32);
            w.labels("nParticles", nParticles);
            w.doubles("volume", volume);
            w.doubles("diameter", diameter);
            w.doubles("centre", centre, 3);
            w.doubles("velocity", velocity, 3);
            w.doubles("sphericity", sphericity);
            w.dataset("touches", H5T_STD_U8LE, H5T_NATIVE_UINT8, touches.data(), n);
            w.dataset("wrapsPeriod", H5T_STD_U8LE, H5T_NATIVE_UINT8, wraps.data(), n);
            w.labels("offsets", offsets);
            w.labels("ids", ids);
            w.labels("nDismissed", {f.nDismissed});
            w.labels("dismissedParticles", {f.nDismissedParticles});
            w.doubles("intactLength", {f.intactLength()});
            w.strings("phase", o.phaseName, o.phaseName.size());
            w.doubles("connectionDistance", {o.connectionDistance});
            w.labels("minParticles", {o.minParticles});
            w.labels("dimension", {s.model.dim});
            w.doubles("dx", {s.model.dx});
            ok = w.ok;
        }
        if (h >= 0 && H5Fclose(h.id) < 0) ok = false;
        h.id = -1;
    }
    const int err = errno;
    std::error_code ec;
    if (ok) fs::rename(tmp, file, ec);
    if (!ok || ec)
    {
        fs::remove(tmp, ec);
        fatalError(fileErrorMessage("write", file, ok ? ec.value() : err), "droplets");
    }
}

} // namespace sph
