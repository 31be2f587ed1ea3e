#include "Pstream.H"
#include "error.H"

#include <mpi.h>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <iostream>
#include <numeric>
#include <thread>
#include <sys/prctl.h>
#include <unistd.h>

namespace sph
{

bool Pstream::parRun_ = false;
bool Pstream::everyRank_ = false;
int Pstream::rank_ = 0;
int Pstream::size_ = 1;
long long Pstream::bytesSent_ = 0;
long long Pstream::haloBytes_ = 0;
double Pstream::commSeconds_ = 0;
double Pstream::haloSeconds_ = 0;
double Pstream::haloWorkSeconds_ = 0;

double Pstream::wtime()
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Pstream::haloScope::haloScope() : t0_(parRun_ ? MPI_Wtime() : 0), b0_(bytesSent_) {}

Pstream::haloScope::~haloScope()
{
    if (!parRun_) return;
    haloSeconds_ += MPI_Wtime() - t0_;
    haloBytes_ += bytesSent_ - b0_;
}

namespace
{
struct commTimer
{
    double& acc;
    double t0 = MPI_Wtime();
    explicit commTimer(double& a) : acc(a) {}
    ~commTimer() { acc += MPI_Wtime() - t0; }
};
void check(int rc, const char* what)
{
    if (rc != MPI_SUCCESS) fatalError(std::string("MPI call failed: ") + what, "Pstream");
}
}

namespace
{
volatile std::sig_atomic_t commitDepth = 0, pendingSignal = 0;
// set once this rank ends on a fatal error that is being (or has been) reported: mpirun's
// SIGTERM to the ranks still finishing must not print a second FOAM FATAL
volatile std::sig_atomic_t endingOnError = 0;

[[noreturn]] void stopOnSignal(int sig)
{
    // async-signal-safe: write(2) and _exit only
    const char* name = sig == SIGTERM ? "SIGTERM" : (sig == SIGINT ? "SIGINT" : "SIGHUP");
    const char* a = "\n--> FOAM FATAL ERROR:\nStopped by ";
    const char* b = ": the written times are complete (a write under way leaves only a hidden "
                    ".<time>.tmp directory, which the next run removes); restart with the same command\n\n"
                    "FOAM exiting\n\n";
    ssize_t rc = ::write(2, a, std::strlen(a));
    rc = ::write(2, name, std::strlen(name));
    rc = ::write(2, b, std::strlen(b));
    (void)rc;
    ::_exit(128 + sig);
}

void onSignal(int sig)
{
    if (endingOnError) ::_exit(1);
    if (commitDepth > 0) { pendingSignal = sig; return; }
    stopOnSignal(sig);
}
}

Pstream::noInterrupt::noInterrupt() { ++commitDepth; }

Pstream::noInterrupt::~noInterrupt()
{
    if (--commitDepth == 0 && pendingSignal) stopOnSignal(pendingSignal);
}

void Pstream::start(int& argc, char**& argv)
{
    struct sigaction sa;
    std::memset(&sa, 0, sizeof(sa));
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    for (int sig : {SIGTERM, SIGINT, SIGHUP}) sigaction(sig, &sa, nullptr);
    for (int i = 1; i < argc; ++i)
        if (std::string(argv[i]) == "-parallel")
        {
            // a rank ends with its launcher (a killed mpirun would leave it running
            // and writing); the launcher may be gone already
            const pid_t launcher = ::getppid();
            ::prctl(PR_SET_PDEATHSIG, SIGTERM);
            if (::getppid() != launcher) onSignal(SIGTERM);
            init(argc, argv);
            break;
        }
}

int Pstream::fatalExit()
{
    const FatalError e = toFatalError(std::current_exception());
    std::cout.flush();
    if (parRun_ && everyRank_)
    {
        if (master()) e.report(std::cerr);
        std::cerr.flush();
        finalize();
        return 1;
    }
    if (parRun_)
    {
        // an error every rank meets (a dictionary, a reduced check) is printed
        // once, by the master, which then ends the job; a rank that meets one
        // alone prints it with its number
        if (!master())
        {
            std::this_thread::sleep_for(std::chrono::seconds(2));
            std::cerr << "[processor " << rank_ << "]\n";
        }
        e.report(std::cerr);
        std::cerr.flush();
        abort(1);
    }
    e.report(std::cerr);
    return 1;
}

void Pstream::markEveryRankError()
{
    everyRank_ = true;
    endingOnError = 1;
}

void Pstream::fatalErrorEveryRank(const std::string& message, const std::string& function)
{
    markEveryRankError();
    fatalError(message, function);
}

std::string Pstream::firstError(const std::string& mine)
{
    if (!parRun_) return mine;
    std::vector<long long> counts;
    const std::vector<char> all = allGatherBytes(std::vector<char>(mine.begin(), mine.end()), &counts);
    std::size_t at = 0;
    for (int r = 0; r < size_; ++r)
    {
        if (counts[r] > 0)
        {
            const std::string text(all.begin() + at, all.begin() + at + counts[r]);
            return r == 0 ? text : "[processor " + std::to_string(r) + "] " + text;
        }
        at += std::size_t(counts[r]);
    }
    return {};
}

void Pstream::init(int& argc, char**& argv)
{
    int provided = 0;
    check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    if (provided < MPI_THREAD_FUNNELED)
        fatalError("the MPI library does not provide MPI_THREAD_FUNNELED (needed with OpenMP threads)", "Pstream");
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    parRun_ = true;
}

void Pstream::finalize()
{
    if (parRun_) MPI_Finalize();
    parRun_ = false;
}

void Pstream::abort(int code)
{
    if (parRun_) MPI_Abort(MPI_COMM_WORLD, code);
    std::exit(code);
}

void Pstream::barrier()
{
    if (parRun_) { commTimer t(commSeconds_); MPI_Barrier(MPI_COMM_WORLD); }
}

double Pstream::reduceMax(double v)
{
    if (!parRun_) return v;
    commTimer t(commSeconds_);
    double r;
    MPI_Allreduce(&v, &r, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return r;
}

double Pstream::reduceMin(double v)
{
    if (!parRun_) return v;
    commTimer t(commSeconds_);
    double r;
    MPI_Allreduce(&v, &r, 1, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
    return r;
}

long long Pstream::reduceSum(long long v)
{
    if (!parRun_) return v;
    commTimer t(commSeconds_);
    long long r;
    MPI_Allreduce(&v, &r, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    return r;
}

long long Pstream::exscanSum(long long v)
{
    if (!parRun_) return 0;
    commTimer t(commSeconds_);
    long long r = 0;
    MPI_Exscan(&v, &r, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
    return rank_ == 0 ? 0 : r;
}

std::string Pstream::broadcast(const std::string& s)
{
    std::vector<char> b(s.begin(), s.end());
    broadcastBytes(b);
    return std::string(b.begin(), b.end());
}

void Pstream::reduceSum(std::vector<long long>& v)
{
    if (!parRun_ || v.empty()) return;
    commTimer t(commSeconds_);
    MPI_Allreduce(MPI_IN_PLACE, v.data(), int(v.size()), MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
}

void Pstream::reduceMax(std::vector<double>& v)
{
    if (!parRun_ || v.empty()) return;
    commTimer t(commSeconds_);
    MPI_Allreduce(MPI_IN_PLACE, v.data(), int(v.size()), MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
}

double Pstream::reduceSumLog(double v)
{
    if (!parRun_) return v;
    commTimer t(commSeconds_);
    double r;
    MPI_Allreduce(&v, &r, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    return r;
}

std::vector<char> Pstream::allGatherBytes(const std::vector<char>& mine, std::vector<long long>* counts)
{
    if (!parRun_)
    {
        if (counts) counts->assign(1, (long long)mine.size());
        return mine;
    }
    commTimer t(commSeconds_);
    long long n = (long long)mine.size();
    std::vector<long long> c(size_);
    MPI_Allgather(&n, 1, MPI_LONG_LONG, c.data(), 1, MPI_LONG_LONG, MPI_COMM_WORLD);
    std::vector<int> ci(size_), di(size_);
    long long total = 0;
    for (int r = 0; r < size_; ++r)
    {
        if (total + c[r] > (long long)(2147483647))
            fatalError("a gather exceeds 2 GiB (MPI int counts)", "Pstream::allGatherBytes");
        ci[r] = int(c[r]); di[r] = int(total); total += c[r];
    }
    std::vector<char> all(total);
    MPI_Allgatherv(mine.data(), int(n), MPI_BYTE, all.data(), ci.data(), di.data(), MPI_BYTE, MPI_COMM_WORLD);
    bytesSent_ += n*(size_ - 1);
    if (counts) *counts = c;
    return all;
}

std::vector<std::vector<char>> Pstream::allToAllBytes(const std::vector<std::vector<char>>& send)
{
    if (!parRun_) return {send.at(0)};
    commTimer t(commSeconds_);
    std::vector<long long> sc(size_), rc(size_);
    for (int q = 0; q < size_; ++q) sc[q] = (long long)send[q].size();
    MPI_Alltoall(sc.data(), 1, MPI_LONG_LONG, rc.data(), 1, MPI_LONG_LONG, MPI_COMM_WORLD);
    long long most = 0;
    for (int q = 0; q < size_; ++q) most = std::max(most, std::max(sc[q], rc[q]));
    // a collective check: every rank fails alike, none waits in a half-posted exchange
    long long mostAll = 0;
    MPI_Allreduce(&most, &mostAll, 1, MPI_LONG_LONG, MPI_MAX, MPI_COMM_WORLD);
    if (mostAll > 2147483647LL)
        fatalError(msg() << "a message of " << mostAll << " bytes exceeds MPI's 2 GiB count: run on more ranks "
                   "(fewer particles per rank)", "Pstream::allToAllBytes");
    std::vector<std::vector<char>> recv(size_);
    std::vector<MPI_Request> req;
    req.reserve(2*size_);
    for (int q = 0; q < size_; ++q)
    {
        recv[q].resize(rc[q]);
        if (q == rank_) { recv[q] = send[q]; continue; }
        if (rc[q] > 0)
        {
            req.emplace_back();
            MPI_Irecv(recv[q].data(), int(rc[q]), MPI_BYTE, q, 71, MPI_COMM_WORLD, &req.back());
        }
    }
    for (int q = 0; q < size_; ++q)
        if (q != rank_ && sc[q] > 0)
        {
            req.emplace_back();
            MPI_Isend(send[q].data(), int(sc[q]), MPI_BYTE, q, 71, MPI_COMM_WORLD, &req.back());
            bytesSent_ += sc[q];
        }
    MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE);
    return recv;
}

void Pstream::exchangeBytes(const std::vector<int>& procs, const std::vector<std::vector<char>>& send,
                            std::vector<std::vector<char>>& recv, int tag)
{
    if (!parRun_ || procs.empty()) return;
    commTimer t(commSeconds_);
    std::vector<MPI_Request> req;
    req.reserve(2*procs.size());
    for (std::size_t k = 0; k < procs.size(); ++k)
        if (!recv[k].empty())
        {
            req.emplace_back();
            MPI_Irecv(recv[k].data(), int(recv[k].size()), MPI_BYTE, procs[k], tag, MPI_COMM_WORLD, &req.back());
        }
    for (std::size_t k = 0; k < procs.size(); ++k)
        if (!send[k].empty())
        {
            req.emplace_back();
            MPI_Isend(send[k].data(), int(send[k].size()), MPI_BYTE, procs[k], tag, MPI_COMM_WORLD, &req.back());
            bytesSent_ += (long long)send[k].size();
        }
    MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE);
}

void Pstream::broadcastBytes(std::vector<char>& buf)
{
    if (!parRun_) return;
    commTimer t(commSeconds_);
    long long n = (long long)buf.size();
    MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    buf.resize(n);
    MPI_Bcast(buf.data(), int(n), MPI_BYTE, 0, MPI_COMM_WORLD);
}

} // namespace sph
