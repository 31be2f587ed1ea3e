// sph4foam: template part of cellList (see cellList.H)
#pragma once

#include "compactRange.H"

namespace sph
{

template<class Init, class Batch, class Finish>
void cellList::buildNeighbourLists(const particleFields& P, Init&& init, Batch&& batch, Finish&& finish)
{
    const std::size_t n = nOwned_;
    start_.assign(n + 1, 0);
    nFluid_.assign(n, 0);
    const int nt = omp_get_max_threads();
    threadBuf_.resize(nt);
    threadVal_.resize(nt);
    std::vector<std::size_t> threadCount(nt + 1, 0);
    const scalar R2 = R_*R_;
    const std::int32_t wallKind = std::int32_t(particleKind::wall);
    // candidates come from the canonical cell index (entries, not particles)
    const scalar* __restrict xp = mx_.data();
    const scalar* __restrict yp = my_.data();
    const scalar* __restrict zp = mz_.data();
    const std::int32_t* __restrict mkind = mkind_.data();
    const std::int32_t* __restrict kind = P.kind.data();
    const std::uint32_t* __restrict mmap = mmap_.data();

    // thread ranges of equal estimated work: a fluid particle keeps every
    // neighbour, a wall only fluid ones and skips cells without fluid (weight 4 : 1),
    // each weight scaled by the time per unit of weight its index range's thread took
    // last step (feedback: the particles hardly move in index order between steps).
    // Only the split depends on it, never a list or a value.
    auto weight = [&](std::size_t a) { return kind[a] != wallKind ? 4.0 : 1.0; };
    const bool scaled = splitScale_.size() == std::size_t(nt);
    std::vector<std::size_t> split(nt + 1, n);
    split[0] = 0;
    {
        double total = 0;
        int r = 0;
        for (std::size_t a = 0; a < n; ++a)
        {
            while (scaled && r < nt - 1 && a >= lastSplit_[r + 1]) ++r;
            total += weight(a)*(scaled ? splitScale_[r] : 1.0);
        }
        double acc = 0;
        int t = 1;
        r = 0;
        for (std::size_t a = 0; a < n && t < nt; ++a)
        {
            while (scaled && r < nt - 1 && a >= lastSplit_[r + 1]) ++r;
            acc += weight(a)*(scaled ? splitScale_[r] : 1.0);
            while (t < nt && acc*nt >= total*t) split[t++] = a + 1;
        }
    }
    std::vector<double> seconds(nt, 0), work(nt, 0);

    #pragma omp parallel num_threads(nt)
    {
        const int t = omp_get_thread_num();
        const std::size_t lo = split[t], hi = split[t + 1];
        // the first thread's part is the front of the lists: it writes them in place
        // (in place; buffers only grow, past their used part, so no zero fill per step)
        auto& buf = t == 0 ? nbr_ : threadBuf_[t];
        auto& vals = t == 0 ? val_ : threadVal_[t];
        std::size_t used = 0;
        const double t0 = omp_get_wtime();
        // candidates of one particle, fluid neighbours first: indices, squared distances
        std::vector<std::uint32_t> candF(256), candO(256);
        std::vector<scalar> r2F(256), r2O(256), rowR2(64);
        for (std::size_t a = lo; a < hi; ++a)
        {
            start_[a] = std::uint32_t(used);   // local offset for now
            const std::uint32_t ea = minv_[a];
            const scalar xa = xp[ea], ya = yp[ea], za = zp[ea];
            const bool onlyFluid = kind[a] == wallKind;
            std::size_t nF = 0, nO = 0;
            rowRanges rows[maxStencilRows];
            const int nRows = stencilRows(xa, ya, za, rows);
            for (int r = 0; r < nRows; ++r)
                {
                    const std::uint32_t* rg = rows[r].r;
                    const std::uint32_t b0 = rg[0], len = rg[1] - rg[0];
                    if (len == 0) continue;
                    // a wall keeps fluid neighbours only: skip ranges without fluid
                    if (onlyFluid && fluidPrefix_[rg[1]] == fluidPrefix_[b0]) continue;
                    if (rowR2.size() < len) rowR2.resize(2*len);
                    if (candF.size() < nF + len) { candF.resize(2*(nF + len)); r2F.resize(2*(nF + len)); }
                    if (candO.size() < nO + len) { candO.resize(2*(nO + len)); r2O.resize(2*(nO + len)); }
                    compactRange(xa, ya, za, ea, b0, len, xp, yp, zp, mkind, R2, onlyFluid,
                                 rowR2.data(), candF.data(), r2F.data(), nF, candO.data(), r2O.data(), nO);
                }
            const std::size_t mF = nF, mO = nO;
            const std::size_t off = used;
            used += mF + mO;
            if (buf.size() < used)
            {
                buf.resize(std::max(2*buf.size(), used + 4096));
                vals.resize(buf.size());
            }
            for (std::size_t k = 0; k < mF; ++k) buf[off + k] = mmap[candF[k]];
            for (std::size_t k = 0; k < mO; ++k) buf[off + mF + k] = mmap[candO[k]];
            nFluid_[a] = std::uint32_t(mF);
            auto acc = init(a);
            batch(acc, a, r2F.data(), vals.data() + off, mF);
            batch(acc, a, r2O.data(), vals.data() + off + mF, mO);
            finish(a, acc);
        }
        threadCount[t + 1] = used;
        seconds[t] = omp_get_wtime() - t0;
        for (std::size_t a = lo; a < hi; ++a) work[t] += weight(a);
        #pragma omp barrier
        #pragma omp single
        {
            for (int i = 0; i < nt; ++i) threadCount[i + 1] += threadCount[i];
            // the first thread's part stays; entries past the total are unused
            if (nbr_.size() < threadCount[nt]) { nbr_.resize(threadCount[nt]); val_.resize(threadCount[nt]); }
        }
        if (t > 0) for (std::size_t a = lo; a < hi; ++a) start_[a] += std::uint32_t(threadCount[t]);
        // the other threads' parts are copied behind it, every thread an equal share
        const std::size_t rest = threadCount[nt] - threadCount[1];
        const std::size_t c0 = threadCount[1] + rest*t/nt, c1 = threadCount[1] + rest*(t + 1)/nt;
        for (int s = 1; s < nt; ++s)
        {
            const std::size_t s0 = std::max(c0, threadCount[s]), s1 = std::min(c1, threadCount[s + 1]);
            if (s0 >= s1) continue;
            const std::size_t o = s0 - threadCount[s];
            std::copy(threadBuf_[s].begin() + o, threadBuf_[s].begin() + o + (s1 - s0), nbr_.begin() + s0);
            std::copy(threadVal_[s].begin() + o, threadVal_[s].begin() + o + (s1 - s0), val_.begin() + s0);
        }
    }
    start_[n] = std::uint32_t(threadCount[nt]);
    // seconds per unit of weight of each range (a range without work or time: the mean)
    double sumS = 0, sumW = 0;
    for (int t = 0; t < nt; ++t) { sumS += seconds[t]; sumW += work[t]; }
    const double mean = sumW > 0 && sumS > 0 ? sumS/sumW : 1.0;
    splitScale_.resize(nt);
    for (int t = 0; t < nt; ++t)
        splitScale_[t] = work[t] > 0 && seconds[t] > 0 ? seconds[t]/work[t] : mean;
    lastSplit_ = split;
}

} // namespace sph
