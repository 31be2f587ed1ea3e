/*---------------------------------------------------------------------------*\
  sph4foam: the one door to MPI (named after OpenFOAM's Pstream).

Description
    A run is serial (no MPI_Init: every call below is the identity) or parallel
    (sphFoam -parallel under mpirun: MPI_COMM_WORLD, MPI_THREAD_FUNNELED, so
    only the master thread calls MPI, between the OpenMP loops).

    Only byte-level primitives live here; the solver's exchanges (halo,
    migration, mirror-point queries, ordered reductions) are built on them.
    Reductions of doubles by sum are NOT order-free in MPI (the algorithm
    depends on the rank count): they are used for logged figures only. Every
    sum that feeds back into the state is gathered and added in a fixed
    (particle id) order instead, so that serial and parallel runs agree bit
    for bit (see docs/design/mpi.md).
\*---------------------------------------------------------------------------*/
#pragma once

#include "primitives.H"

#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace sph
{

class Pstream
{
public:
    //- Start MPI (sphFoam -parallel); without it the run is serial
    static void init(int& argc, char**& argv);
    //- An application's start: MPI when argv holds -parallel (init); in either case
    //  SIGTERM, SIGINT and SIGHUP end the process at once, or at the end of a
    //  commit (noInterrupt), and a rank dies with the process that launched it
    //  (a killed mpirun leaves no rank running)
    static void start(int& argc, char**& argv);
    //- The handler of a main's function-try-block in an application that may run
    //  in parallel: reports the current exception once (the master; a rank that
    //  meets an error alone, with its number) and ends every rank; exit code 1
    static int fatalExit();
    //- The first error message of any rank (rank order; empty: none failed), on
    //  every rank: a collective check of a step that may fail on some ranks only
    static std::string firstError(const std::string& mine);
    //- A fatal error that every rank raises together (after firstError): fatalExit
    //  then prints it once and ends every rank normally (exit 1, no MPI_Abort)
    [[noreturn]] static void fatalErrorEveryRank(const std::string& message, const std::string& function);
    //- Call a check whose every error is one that all ranks meet together (its
    //  tests are on data alike on every rank, or reduced): an error it raises is
    //  reported as fatalErrorEveryRank's
    //- The error under way is one every rank meets: reported once, by the master; from
    //  here a termination signal (mpirun ending the other ranks) ends the rank silently
    static void markEveryRankError();

    template<class F>
    static void everyRank(F&& check)
    {
        try { check(); }
        catch (...) { markEveryRankError(); throw; }
    }

    //- While one lives, a termination signal waits until it ends (a commit of
    //  renames that must not stop halfway)
    class noInterrupt
    {
    public:
        noInterrupt();
        ~noInterrupt();
        noInterrupt(const noInterrupt&) = delete;
        noInterrupt& operator=(const noInterrupt&) = delete;
    };
    static void finalize();
    [[noreturn]] static void abort(int code);

    static bool parRun() { return parRun_; }
    static int myProcNo() { return rank_; }
    static int nProcs() { return size_; }
    static bool master() { return rank_ == 0; }

    static void barrier();

    // exact reductions (any order gives the same result)
    static double reduceMax(double v);
    static double reduceMin(double v);
    static long long reduceSum(long long v);
    //- Sum of v over the ranks before this one (0 on the master)
    static long long exscanSum(long long v);
    //- A master's string on every rank
    static std::string broadcast(const std::string& s);
    static void reduceSum(std::vector<long long>& v);
    static void reduceMax(std::vector<double>& v);
    //- Sum of doubles in MPI's order: for logged figures only (not bitwise across rank counts)
    static double reduceSumLog(double v);

    //- Every rank's bytes, concatenated in rank order; counts[r] bytes of rank r
    static std::vector<char> allGatherBytes(const std::vector<char>& mine, std::vector<long long>* counts = nullptr);
    //- send[q] goes to rank q; returns what each rank sent to this one
    static std::vector<std::vector<char>> allToAllBytes(const std::vector<std::vector<char>>& send);
    //- Point to point with known sizes: send[k] to procs[k], recv[k] (pre-sized) from procs[k]
    static void exchangeBytes(const std::vector<int>& procs, const std::vector<std::vector<char>>& send,
                              std::vector<std::vector<char>>& recv, int tag);
    static void broadcastBytes(std::vector<char>& buf);

    //- Typed gathers of trivially copyable records
    template<class T>
    static std::vector<T> allGather(const std::vector<T>& mine)
    {
        static_assert(std::is_trivially_copyable_v<T>);
        if (!parRun_) return mine;
        std::vector<char> b(mine.size()*sizeof(T));
        if (!b.empty()) std::memcpy(b.data(), mine.data(), b.size());
        const std::vector<char> all = allGatherBytes(b);
        std::vector<T> out(all.size()/sizeof(T));
        if (!all.empty()) std::memcpy(out.data(), all.data(), all.size());
        return out;
    }

    //- Typed all-to-all of trivially copyable records: send[q] goes to rank q;
    //  returns what each rank sent to this one
    template<class T>
    static std::vector<std::vector<T>> allToAll(const std::vector<std::vector<T>>& send)
    {
        static_assert(std::is_trivially_copyable_v<T>);
        std::vector<std::vector<char>> b(send.size());
        for (std::size_t q = 0; q < send.size(); ++q)
        {
            b[q].resize(send[q].size()*sizeof(T));
            if (!b[q].empty()) std::memcpy(b[q].data(), send[q].data(), b[q].size());
        }
        const std::vector<std::vector<char>> recv = allToAllBytes(b);
        std::vector<std::vector<T>> out(recv.size());
        for (std::size_t q = 0; q < recv.size(); ++q)
        {
            out[q].resize(recv[q].size()/sizeof(T));
            if (!out[q].empty()) std::memcpy(out[q].data(), recv[q].data(), out[q].size()*sizeof(T));
        }
        return out;
    }

    //- Bytes sent by this rank through Pstream since the last reset (halo,
    //  migration, queries, gathers): the benchmark's figure
    static long long bytesSent() { return bytesSent_; }
    static double commSeconds() { return commSeconds_; }
    //- Of these, the halo's: ghost creation, ghost updates and migration, with
    //  their packing and unpacking (and the wait for the slowest neighbour)
    static long long haloBytesSent() { return haloBytes_; }
    static double haloSeconds() { return haloSeconds_; }
    //- Of the halo time, the local work: choosing, packing and unpacking ghosts
    //  (no MPI call, no waiting)
    static double haloWorkSeconds() { return haloWorkSeconds_; }
    static void addHaloWork(double s) { haloWorkSeconds_ += s; }
    static double wtime();
    static void resetCounters() { bytesSent_ = 0; commSeconds_ = 0; haloBytes_ = 0; haloSeconds_ = 0; haloWorkSeconds_ = 0; }

    //- While one lives, the bytes sent and the time it lives count as halo
    class haloScope
    {
    public:
        haloScope();
        ~haloScope();
        haloScope(const haloScope&) = delete;
        haloScope& operator=(const haloScope&) = delete;
    private:
        double t0_;
        long long b0_;
    };

private:
    static bool parRun_, everyRank_;
    static int rank_, size_;
    static long long bytesSent_, haloBytes_;
    static double commSeconds_, haloSeconds_, haloWorkSeconds_;
};

//- Append the bytes of trivially copyable values to a buffer, and read them back
template<class T>
inline void putBytes(std::vector<char>& b, const T& v)
{
    const std::size_t o = b.size();
    b.resize(o + sizeof(T));
    std::memcpy(b.data() + o, &v, sizeof(T));
}
template<class T>
inline T getBytes(const char*& p)
{
    T v;
    std::memcpy(&v, p, sizeof(T));
    p += sizeof(T);
    return v;
}

} // namespace sph
