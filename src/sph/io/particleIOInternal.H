/*---------------------------------------------------------------------------*\
  sph4foam: particle I/O internals, shared by vtkhdfIO.C, vtpIO.C and
  timeDirectory.C (not a public header: include particleIO.H).

Description
    The small helpers the particle file writers and the time directory share: the
    RAII handle of an HDF5 id, HDF5's set-up (quiet, no exit handler), the status
    of a write (its first failure) and the message of a failed write; and the two
    writers (VTKHDF in vtkhdfIO.C, VTP in vtpIO.C) that timeDirectory.C calls.
\*---------------------------------------------------------------------------*/
#pragma once

#include "particleIO.H"
#include "error.H"

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>

namespace sph
{

namespace fs = std::filesystem;

namespace particleIOInternal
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

//- HDF5 quiet (its error stack goes into our message instead of HDF5-DIAG lines on
//  stderr) and without its exit handler: after a failed close (a full disk) the
//  handler flushed the half-closed file again at exit, and crashed
inline void h5init()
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
inline std::string writeError(const fs::path& file, int err, const std::string& detail)
{
    if (err) return fileErrorMessage("write", file, err) + (detail.empty() ? "" : " (" + detail + ")");
    return "cannot write " + file.string() + ": " + detail + "\ncheck the file system of "
           + file.parent_path().string();
}

//- Write particles [0, nOwned) to the VTKHDF file (vtkhdfIO.C); collective: all
//  ranks together into one file (parallel HDF5). A failure is kept in st
void writeVTKHDF(const fs::path& file, particleFields& P, const particleFileMeta& meta, bool collective,
                 writeStatus& st);

//- Write particles [0, nOwned) to the .vtp file (vtpIO.C); collective: all ranks
//  together into one file (MPI-IO). A failure is kept in st. Returns the file's
//  size when complete (checked before the time is committed)
std::uint64_t writeVTP(const fs::path& file, particleFields& P, const particleFileMeta& meta, bool collective,
                       writeStatus& st);

} // namespace particleIOInternal

} // namespace sph
