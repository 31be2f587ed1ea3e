#include "decomposition.H"
#include "error.H"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>

namespace sph
{

namespace
{

//- Cuts along direction d splitting the subset at the cumulative-weight fractions
//  'fractions' (increasing, in (0, 1)); each cut midway between two distinct
//  coordinates, at the boundary whose weight is nearest the target
std::vector<scalar> cutsAt(const particleFields& P, const std::vector<scalar>* w,
                           std::vector<std::uint32_t>& subset, int d, const std::vector<scalar>& fractions, scalar hi)
{
    const std::vector<scalar>& c = d == 0 ? P.x : (d == 1 ? P.y : P.z);
    std::stable_sort(subset.begin(), subset.end(), [&](std::uint32_t a, std::uint32_t b) { return c[a] < c[b]; });
    const std::size_t n = subset.size();
    std::vector<scalar> cum(n);
    scalar W = 0;
    for (std::size_t k = 0; k < n; ++k)
    {
        W += w ? (*w)[subset[k]] : decomposition::weight(P.kind[subset[k]]);
        cum[k] = W;
    }
    std::vector<scalar> cuts;
    for (scalar f : fractions)
    {
        const scalar target = f*W;
        // boundaries b: between sorted positions b and b + 1 with distinct coordinates
        std::size_t p = std::size_t(std::lower_bound(cum.begin(), cum.end(), target) - cum.begin());
        if (p >= n) p = n ? n - 1 : 0;
        long left = long(p), right = long(p);
        while (left >= 0 && (left + 1 >= long(n) || c[subset[left]] == c[subset[left + 1]])) --left;
        while (right + 1 < long(n) && c[subset[right]] == c[subset[right + 1]]) ++right;
        const bool hasLeft = left >= 0, hasRight = right + 1 < long(n);
        scalar cut = hi;
        if (hasLeft || hasRight)
        {
            long b;
            if (hasLeft && hasRight) b = std::abs(cum[left] - target) <= std::abs(cum[right] - target) ? left : right;
            else b = hasLeft ? left : right;
            cut = 0.5*(c[subset[b]] + c[subset[b + 1]]);
        }
        if (!cuts.empty()) cut = std::max(cut, cuts.back());
        cuts.push_back(cut);
    }
    return cuts;
}

int partOf(const std::vector<scalar>& cuts, scalar v)
{
    return int(std::upper_bound(cuts.begin(), cuts.end(), v) - cuts.begin());
}

scalar coordOf(const particleFields& P, std::uint32_t i, int d) { return d == 0 ? P.x[i] : (d == 1 ? P.y[i] : P.z[i]); }

} // namespace

decomposition decomposition::read(const dictionary& d, int dim, const Vec3& domainMin, const Vec3& domainMax)
{
    decomposition dec;
    dec.dim_ = dim;
    dec.domainMin_ = domainMin;
    dec.domainMax_ = domainMax;
    dec.nProcs_ = d.get<int>("numberOfSubdomains");
    if (dec.nProcs_ < 1)
        fatalIOError(msg() << "numberOfSubdomains must be at least 1, not " << dec.nProcs_,
                     d.location("numberOfSubdomains"), d.scopedKey("numberOfSubdomains"));
    const std::vector<word> methods{"simple", "hierarchical", "rcb"};
    const entry& me = d.lookupEntry("method");
    const word m = valueString(me);
    if (m == "scotch" || m == "metis" || m == "kahip" || m == "ptscotch")
        fatalIOError("method " + m + " partitions a mesh graph; particles are split geometrically here. Use rcb "
                     "for a load-balanced split (recursive coordinate bisection on particle counts)",
                     d.location("method"), d.scopedKey("method"), methods);
    dec.method_ = d.getWord("method", methods);
    if (dec.method_ == "simple" || dec.method_ == "hierarchical")
    {
        const dictionary& c = d.subDict(dec.method_ + "Coeffs");
        c.checkKeys(dec.method_ == "simple" ? std::vector<word>{"n", "delta"}
                                            : std::vector<word>{"n", "delta", "order"});
        const Vec3 nv = c.get<Vec3>("n");
        const std::vector<int> n{int(std::lround(nv.x)), int(std::lround(nv.y)), int(std::lround(nv.z))};
        if (n[0] < 1 || n[1] < 1 || n[2] < 1 || std::abs(nv.x - n[0]) + std::abs(nv.y - n[1]) + std::abs(nv.z - n[2]) > 1e-9)
            fatalIOError("n must be three positive integers (nx ny nz)", c.location("n"), c.scopedKey("n"));
        dec.n_ = {n[0], n[1], n[2]};
        if (dim == 2 && n[2] != 1)
            fatalIOError(msg() << "n (" << n[0] << " " << n[1] << " " << n[2] << ") splits z, but the case is 2D: "
                         "use n (nx ny 1)", c.location("n"), c.scopedKey("n"));
        if (n[0]*n[1]*n[2] != dec.nProcs_)
            fatalIOError(msg() << "n (" << n[0] << " " << n[1] << " " << n[2] << ") makes " << n[0]*n[1]*n[2]
                         << " subdomains but numberOfSubdomains is " << dec.nProcs_
                         << ": make the product of n equal to numberOfSubdomains", c.location("n"), c.scopedKey("n"));
        if (dec.method_ == "hierarchical")
        {
            const word order = c.getOrDefault<word>("order", "xyz");
            std::array<int, 3> o{-1, -1, -1};
            bool ok = order.size() == 3;
            for (int k = 0; k < 3 && ok; ++k)
            {
                o[k] = order[k] == 'x' ? 0 : (order[k] == 'y' ? 1 : (order[k] == 'z' ? 2 : -1));
                ok = o[k] >= 0 && std::count(order.begin(), order.end(), order[k]) == 1;
            }
            if (!ok)
                fatalIOError("order must be a permutation of xyz", c.location("order"), c.scopedKey("order"),
                             {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx"});
            dec.order_ = o;
        }
    }
    return dec;
}

int decomposition::processorOf(const Vec3& r) const
{
    for (int p = 0; p < int(boxes_.size()); ++p)
    {
        const auto& b = boxes_[p];
        bool in = true;
        for (int d = 0; d < dim_ && in; ++d)
            in = (r[d] >= b.min[d] || b.min[d] <= domainMin_[d]) && (r[d] < b.max[d] || b.max[d] >= domainMax_[d]);
        if (in) return p;
    }
    return 0;
}

std::vector<int> decomposition::decompose(const particleFields& P, const std::vector<scalar>* weights)
{
    const std::size_t N = P.nOwned;
    std::vector<int> proc(N, 0);
    boxes_.assign(nProcs_, subdomainBox{domainMin_, domainMax_});
    std::vector<std::uint32_t> all(N);
    std::iota(all.begin(), all.end(), 0u);
    auto fractions = [](int k) { std::vector<scalar> f; for (int j = 1; j < k; ++j) f.push_back(scalar(j)/k); return f; };

    if (method_ == "simple")
    {
        std::array<std::vector<scalar>, 3> cuts;
        for (int d = 0; d < dim_; ++d)
        {
            std::vector<std::uint32_t> s = all;
            cuts[d] = cutsAt(P, weights, s, d, fractions(n_[d]), domainMax_[d]);
        }
        for (std::size_t i = 0; i < N; ++i)
        {
            int part[3] = {0, 0, 0};
            for (int d = 0; d < dim_; ++d) part[d] = partOf(cuts[d], coordOf(P, std::uint32_t(i), d));
            proc[i] = part[0] + n_[0]*(part[1] + n_[1]*part[2]);
        }
        for (int p = 0; p < nProcs_; ++p)
        {
            const int part[3] = {p % n_[0], (p/n_[0]) % n_[1], p/(n_[0]*n_[1])};
            for (int d = 0; d < dim_; ++d)
            {
                if (part[d] > 0) boxes_[p].min[d] = cuts[d][part[d] - 1];
                if (part[d] < n_[d] - 1) boxes_[p].max[d] = cuts[d][part[d]];
            }
        }
        return proc;
    }

    // hierarchical and rcb: nested splits of subsets
    std::function<void(std::vector<std::uint32_t>&, int, int, int, subdomainBox)> split;
    if (method_ == "hierarchical")
    {
        // level l splits along order_[l] into n_[order_[l]] parts; processor index
        // accumulates base*n + part, directions in order
        split = [&](std::vector<std::uint32_t>& s, int level, int base, int, subdomainBox box)
        {
            if (level == 3)
            {
                for (std::uint32_t i : s) proc[i] = base;
                boxes_[base] = box;
                return;
            }
            const int d = order_[level], k = n_[d];
            if (d >= dim_ || k == 1) { split(s, level + 1, base*k, 0, box); return; }
            const auto cuts = cutsAt(P, weights, s, d, fractions(k), box.max[d]);
            std::vector<std::vector<std::uint32_t>> parts(k);
            for (std::uint32_t i : s) parts[partOf(cuts, coordOf(P, i, d))].push_back(i);
            for (int j = 0; j < k; ++j)
            {
                subdomainBox b = box;
                if (j > 0) b.min[d] = cuts[j - 1];
                if (j < k - 1) b.max[d] = cuts[j];
                split(parts[j], level + 1, base*k + j, 0, b);
            }
        };
        split(all, 0, 0, 0, subdomainBox{domainMin_, domainMax_});
        return proc;
    }

    // rcb: nParts processors from 'first' on; cut across the subset's longest extent
    split = [&](std::vector<std::uint32_t>& s, int nParts, int first, int, subdomainBox box)
    {
        if (nParts == 1 || s.empty())
        {
            for (std::uint32_t i : s) proc[i] = first;
            for (int p = first; p < first + nParts; ++p) boxes_[p] = box;
            return;
        }
        int d = 0;
        scalar best = -1;
        for (int k = 0; k < dim_; ++k)
        {
            scalar lo = 1e300, hi = -1e300;
            for (std::uint32_t i : s) { lo = std::min(lo, coordOf(P, i, k)); hi = std::max(hi, coordOf(P, i, k)); }
            if (hi - lo > best*(1 + 1e-12)) { best = hi - lo; d = k; }
        }
        const int k1 = nParts/2;
        const auto cuts = cutsAt(P, weights, s, d, {scalar(k1)/nParts}, box.max[d]);
        std::vector<std::uint32_t> a, b;
        for (std::uint32_t i : s) (coordOf(P, i, d) < cuts[0] ? a : b).push_back(i);
        subdomainBox ba = box, bb = box;
        ba.max[d] = cuts[0];
        bb.min[d] = cuts[0];
        split(a, k1, first, 0, ba);
        split(b, nParts - k1, first + k1, 0, bb);
    };
    split(all, nProcs_, 0, 0, subdomainBox{domainMin_, domainMax_});
    return proc;
}

} // namespace sph
