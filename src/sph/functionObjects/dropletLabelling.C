#include "dropletLabelling.H"
#include "clusterLabelling.H"
#include "error.H"
#include "kernels.H"
#include "Pstream.H"

#include <openssl/evp.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sph
{

namespace
{

//- A particle of the phase (or of the intactLength patch: anchor) as it travels between ranks
struct dropletParticle
{
    label id = 0, label_ = 0;
    scalar x = 0, y = 0, z = 0, ux = 0, uy = 0, uz = 0, m = 0, V = 0;
    std::int32_t touch = 0, anchor = 0;
    Vec3 pos() const { return Vec3(x, y, z); }
};

//- Equivalent diameter of a volume (2D: of an area per unit depth)
scalar equivalentDiameter(scalar V, int dim)
{
    return dim == 2 ? std::sqrt(4*V/kernels::pi) : std::cbrt(6*V/kernels::pi);
}

//- Along each periodic direction the droplet's coordinates unwrapped: cut the period
//  at the widest gap between the particles' wrapped coordinates, so a droplet across
//  the face is contiguous; none wider than d (the period covered): wrapsPeriod, and
//  the minimum image from the smallest-id particle instead (dropletLabelling.H)
std::vector<Vec3> unwrapped(const std::vector<dropletParticle>& all, const std::uint32_t* idx, std::size_t n,
                            const periodicBox& box, scalar d, std::uint8_t& wraps)
{
    std::vector<Vec3> x(n);
    for (std::size_t k = 0; k < n; ++k) x[k] = all[idx[k]].pos();
    wraps = 0;
    for (int c = 0; c < 3; ++c)
    {
        if (!box.periodic[c]) continue;
        const scalar L = box.length[c];
        scalar lo = x[0][c], hi = lo;
        for (const Vec3& p : x) { lo = std::min(lo, p[c]); hi = std::max(hi, p[c]); }
        if (hi - lo < 0.5*L) continue;      // inside the box: as it is (the common case, no sort)
        std::vector<scalar> s(n);
        for (std::size_t k = 0; k < n; ++k) s[k] = box.wrap(x[k])[c];
        std::sort(s.begin(), s.end());
        scalar gap = s[0] + L - s[n - 1], cut = s[0];       // the gap across the face
        for (std::size_t k = 1; k < n; ++k)
            if (s[k] - s[k - 1] > gap) { gap = s[k] - s[k - 1]; cut = s[k]; }
        if (gap > d)
            for (Vec3& p : x) { p[c] = box.wrap(p)[c]; if (p[c] < cut) p[c] += L; }   // from cut to cut + L
        else
        {
            wraps |= std::uint8_t(1u << c);
            for (Vec3& p : x) p[c] = x[0][c] + box.minImage(x[0], p)[c];
        }
    }
    return x;
}

//- One cluster's row from its particles all[idx[0..n)], sorted by id (the order of every sum)
dropletRow makeRow(const std::vector<dropletParticle>& all, const std::uint32_t* idx, std::size_t n,
                   const dropletOptions& o, int dim, const periodicBox& box, scalar d)
{
    auto p = [&](std::size_t k) -> const dropletParticle& { return all[idx[k]]; };
    dropletRow r;
    r.minId = p(0).id;
    r.n = label(n);
    std::vector<Vec3> xs;
    if (box.any()) xs = unwrapped(all, idx, n, box, d, r.wrapsPeriod);
    auto x = [&](std::size_t k) { return box.any() ? xs[k] : p(k).pos(); };
    Vec3 mx, mu;
    for (std::size_t k = 0; k < n; ++k)
    {
        r.V += p(k).V;
        r.M += p(k).m;
        mx += p(k).m*x(k);
        mu += p(k).m*Vec3(p(k).ux, p(k).uy, p(k).uz);
        r.touches = r.touches || p(k).touch;
        r.ids.push_back(p(k).id);
    }
    const Vec3 centre = mx/r.M;             // of the unwrapped droplet
    r.centre = box.wrap(centre);
    r.U = mu/r.M;
    r.d = equivalentDiameter(r.V, dim);
    // paper Fig. 5: the volume inside the equivalent sphere about the centre of mass
    const scalar R2 = 0.25*r.d*r.d;
    scalar inside = 0;
    const Vec3 a = o.axis/mag(o.axis);
    r.sMin = std::numeric_limits<scalar>::infinity();
    r.sMax = -r.sMin;
    for (std::size_t k = 0; k < n; ++k)
    {
        Vec3 rel = x(k) - centre;
        if (dim == 2) rel.z = 0;
        if (dot(rel, rel) <= R2) inside += p(k).V;
        const scalar s = dot(x(k), a);      // the unwrapped extent: across a periodic face
        r.sMin = std::min(r.sMin, s);
        r.sMax = std::max(r.sMax, s);
    }
    r.sphericity = inside/r.V;
    r.key = dropletKey(r.ids);
    return r;
}

//- The rows serialised: fixed part, then the ids
void packRow(std::vector<char>& b, const dropletRow& r)
{
    putBytes(b, r.minId); putBytes(b, r.n); putBytes(b, r.V); putBytes(b, r.M); putBytes(b, r.d);
    putBytes(b, r.sphericity); putBytes(b, r.centre); putBytes(b, r.U); putBytes(b, r.touches);
    putBytes(b, r.sMin); putBytes(b, r.sMax); putBytes(b, r.key); putBytes(b, r.wrapsPeriod);
    for (label id : r.ids) putBytes(b, id);
}

dropletRow unpackRow(const char*& q)
{
    dropletRow r;
    r.minId = getBytes<label>(q); r.n = getBytes<label>(q); r.V = getBytes<scalar>(q); r.M = getBytes<scalar>(q);
    r.d = getBytes<scalar>(q); r.sphericity = getBytes<scalar>(q); r.centre = getBytes<Vec3>(q);
    r.U = getBytes<Vec3>(q); r.touches = getBytes<bool>(q); r.sMin = getBytes<scalar>(q);
    r.sMax = getBytes<scalar>(q); r.key = getBytes<std::array<char, 32>>(q);
    r.wrapsPeriod = getBytes<std::uint8_t>(q);
    r.ids.resize(std::size_t(r.n));
    for (label& id : r.ids) id = getBytes<label>(q);
    return r;
}

std::vector<Vec3> positions(const std::vector<dropletParticle>& p)
{
    std::vector<Vec3> x(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) x[i] = p[i].pos();
    return x;
}

//- Ghosts: every rank's particles within d of this rank's box; send[r] the indices of
//  this rank's liquid sent to rank r, in the order rank r appends them
struct ghostExchange
{
    std::vector<std::vector<std::uint32_t>> sent;
    std::vector<std::size_t> ghostStart;    // rank r's liquid ghosts: [ghostStart[r], ghostStart[r+1])
};

ghostExchange exchangeGhosts(std::vector<dropletParticle>& liquid, std::vector<dropletParticle>& anchors,
                             scalar d, int dim, const periodicBox& pb)
{
    const int nP = Pstream::nProcs(), me = Pstream::myProcNo();
    const scalar inf = std::numeric_limits<scalar>::infinity();
    std::vector<double> box{inf, inf, inf, -inf, -inf, -inf};
    for (const auto* set : {&liquid, &anchors})
        for (const auto& p : *set)
            for (int k = 0; k < 3; ++k) { box[k] = std::min(box[k], p.pos()[k]); box[3 + k] = std::max(box[3 + k], p.pos()[k]); }
    const std::vector<double> boxes = Pstream::allGather(box);
    // within d of rank r's box, or of its periodic images (the labelling pairs by the minimum image)
    auto near = [&](const dropletParticle& p, int r)
    {
        for (int k = 0; k < dim; ++k)
        {
            const scalar x = p.pos()[k], lo = boxes[6*r + k] - d, hi = boxes[6*r + 3 + k] + d;
            const scalar L = pb.periodic[k] ? pb.length[k] : 0;
            const bool in = (x >= lo && x <= hi) || (L > 0 && ((x + L >= lo && x + L <= hi) || (x - L >= lo && x - L <= hi)));
            if (!in) return false;
        }
        return true;
    };
    ghostExchange g;
    g.sent.resize(nP);
    std::vector<std::vector<dropletParticle>> send(nP);
    const std::size_t nLiquid = liquid.size(), nAnchor = anchors.size();
    for (int r = 0; r < nP; ++r)
    {
        if (r == me) continue;
        for (std::size_t i = 0; i < nLiquid; ++i)
            if (near(liquid[i], r)) { g.sent[r].push_back(std::uint32_t(i)); send[r].push_back(liquid[i]); }
        for (std::size_t i = 0; i < nAnchor; ++i) if (near(anchors[i], r)) send[r].push_back(anchors[i]);
    }
    const auto recv = Pstream::allToAll(send);
    g.ghostStart.assign(nP + 1, liquid.size());
    for (int r = 0; r < nP; ++r)
    {
        g.ghostStart[r] = liquid.size();
        for (const auto& p : recv[r]) (p.anchor ? anchors : liquid).push_back(p);
    }
    g.ghostStart[nP] = liquid.size();
    return g;
}

//- Lower the components' labels to the minimum over the shared particles of all
//  ranks, until no label changes anywhere
void mergeLabels(const ghostExchange& g, const std::vector<std::uint32_t>& comp, std::vector<label>& lab)
{
    const int nP = Pstream::nProcs();
    for (;;)
    {
        // to rank r: the labels of what r holds as ghosts, then of r's ghosts here
        std::vector<std::vector<label>> send(nP);
        for (int r = 0; r < nP; ++r)
        {
            for (std::uint32_t i : g.sent[r]) send[r].push_back(lab[comp[i]]);
            for (std::size_t i = g.ghostStart[r]; i < g.ghostStart[r + 1]; ++i) send[r].push_back(lab[comp[i]]);
        }
        const auto recv = Pstream::allToAll(send);
        long long changed = 0;
        auto lower = [&](std::size_t i, label v)
        {
            if (v < lab[comp[i]]) { lab[comp[i]] = v; ++changed; }
        };
        for (int r = 0; r < nP; ++r)
        {
            const std::vector<label>& v = recv[r];
            const std::size_t nG = g.ghostStart[r + 1] - g.ghostStart[r];
            for (std::size_t k = 0; k < nG && k < v.size(); ++k) lower(g.ghostStart[r] + k, v[k]);
            for (std::size_t k = 0; k < g.sent[r].size() && nG + k < v.size(); ++k) lower(g.sent[r][k], v[nG + k]);
        }
        if (Pstream::reduceSum(changed) == 0) return;
    }
}

} // namespace

std::array<char, 32> dropletKey(const std::vector<label>& sortedIds)
{
    std::vector<unsigned char> bytes(8*sortedIds.size());
    for (std::size_t i = 0; i < sortedIds.size(); ++i)
    {
        const std::uint64_t v = std::uint64_t(sortedIds[i]);
        for (int b = 0; b < 8; ++b) bytes[8*i + b] = (unsigned char)(v >> (8*b));   // little-endian
    }
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int len = 0;
    if (!EVP_Digest(bytes.data(), bytes.size(), md, &len, EVP_md5(), nullptr) || len != 16)
        fatalError("OpenSSL's MD5 (EVP_md5) failed", "droplets");
    static const char* hex = "0123456789abcdef";
    std::array<char, 32> key{};
    for (int i = 0; i < 16; ++i) { key[2*i] = hex[md[i] >> 4]; key[2*i + 1] = hex[md[i] & 15]; }
    return key;
}

scalar dropletFrame::volume() const
{
    scalar v = 0;
    for (const auto& r : rows) v += r.V;
    return v;
}

scalar dropletFrame::intactLength() const
{
    const dropletRow* best = nullptr;
    for (const auto& r : rows)              // rows in minId order: the first of the largest
        if (r.touches && (!best || r.n > best->n)) best = &r;
    return best ? best->sMax - best->sMin : 0;
}

namespace
{

//- This rank's share of the clusters, every particle with its label: the clusters
//  that cross no processor boundary and those whose home rank this is
std::vector<dropletParticle> clustersToSum(const runState& s, const dropletOptions& o)
{
    const int dim = s.model.dim, nP = Pstream::nProcs();
    const scalar d = o.connectionDistance*s.model.dx;
    const periodicBox pb = labellingBox(s.model);
    std::vector<dropletParticle> liquid, anchors;
    const particleFields& P = s.P;
    std::size_t nMine = 0;
    for (std::size_t i = 0; i < P.nOwned; ++i)
        nMine += P.kind[i] == std::int32_t(particleKind::fluid) && P.phase[i] == o.phase;
    liquid.reserve(nMine);
    for (std::size_t i = 0; i < P.nOwned; ++i)
    {
        dropletParticle p;
        p.id = P.id[i];
        p.x = P.x[i]; p.y = P.y[i]; p.z = dim == 2 ? 0.0 : P.z[i];
        if (P.kind[i] == std::int32_t(particleKind::fluid) && P.phase[i] == o.phase)
        {
            p.ux = P.ux[i]; p.uy = P.uy[i]; p.uz = P.uz[i];
            p.m = P.m[i];
            p.V = P.m[i]/P.rho[i];
            p.touch = o.region && o.region->inside(p.pos());
            liquid.push_back(p);
        }
        else if (o.patch >= 0 && P.patch[i] == o.patch)
        {
            p.anchor = 1;
            anchors.push_back(p);
        }
    }
    const std::size_t nOwnLiquid = liquid.size();
    ghostExchange g;
    if (Pstream::parRun()) g = exchangeGhosts(liquid, anchors, d, dim, pb);

    // local components, labelled by their smallest id, then merged over the ranks
    std::uint32_t nComp = 0;
    std::vector<std::uint32_t> comp;
    {
        const std::vector<Vec3> x = positions(liquid);
        comp = connectedComponents(pointBins(x, d, dim, pb), liquid.size(), nComp);
        if (o.patch >= 0)
        {
            const std::vector<Vec3> xa = positions(anchors);
            const std::vector<std::uint8_t> near = nearAny(x, pointBins(xa, d, dim, pb));
            for (std::size_t i = 0; i < nOwnLiquid; ++i) liquid[i].touch = liquid[i].touch || near[i];
        }
    }
    std::vector<label> lab(nComp, std::numeric_limits<label>::max());
    for (std::size_t i = 0; i < liquid.size(); ++i) lab[comp[i]] = std::min(lab[comp[i]], liquid[i].id);
    if (Pstream::parRun()) mergeLabels(g, comp, lab);

    // a cluster that crosses no processor boundary (no ghost in it, none of it sent
    // as a ghost) is whole here; the others go to a home rank (label mod nProcs)
    std::vector<std::uint8_t> shared(nComp, 0);
    for (std::size_t i = nOwnLiquid; i < liquid.size(); ++i) shared[comp[i]] = 1;
    for (const auto& sent : g.sent) for (std::uint32_t i : sent) shared[comp[i]] = 1;
    // the clusters kept here move to the front of liquid (no copy), the ghosts are dropped
    std::vector<std::vector<dropletParticle>> out(nP);
    std::size_t keep = 0;
    for (std::size_t i = 0; i < nOwnLiquid; ++i)
    {
        liquid[i].label_ = lab[comp[i]];
        if (shared[comp[i]]) out[std::size_t(liquid[i].label_ % nP)].push_back(liquid[i]);
        else liquid[keep++] = liquid[i];
    }
    liquid.resize(keep);
    std::vector<dropletParticle> home = std::move(liquid);
    if (Pstream::parRun())
    {
        for (const auto& v : Pstream::allToAll(out)) home.insert(home.end(), v.begin(), v.end());
    }
    return home;
}

} // namespace

periodicBox labellingBox(const sphModel& model)
{
    periodicBox b;
    b.min = model.domain.min;
    b.length = model.domain.length();
    b.periodic = model.domain.periodic;
    if (model.dim == 2) b.periodic[2] = false;
    return b;
}

dropletFrame labelDroplets(const runState& s, const dropletOptions& o)
{
    const int dim = s.model.dim, nP = Pstream::nProcs();
    const periodicBox pb = labellingBox(s.model);
    const scalar d = o.connectionDistance*s.model.dx;
    // the labelling's work arrays are gone when this returns
    const std::vector<dropletParticle> home = clustersToSum(s, o);
    // by label, then by id: two stable radix sorts (linear, unlike a comparison sort)
    std::vector<std::uint32_t> order(home.size());
    {
        std::vector<std::uint64_t> byId(home.size()), byLabel(home.size());
        for (std::size_t i = 0; i < home.size(); ++i)
        {
            byId[i] = std::uint64_t(home[i].id);
            byLabel[i] = std::uint64_t(home[i].label_);
            order[i] = std::uint32_t(i);
        }
        order = radixSorted(byLabel, radixSorted(byId, std::move(order)));
    }

    dropletFrame f;
    std::vector<char> rowBytes;
    std::vector<dropletRow> rows;
    auto labelAt = [&](std::size_t k) { return home[order[k]].label_; };
    for (std::size_t b = 0, e = 0; b < home.size(); b = e)
    {
        while (e < home.size() && labelAt(e) == labelAt(b)) ++e;
        if (label(e - b) < o.minParticles) { ++f.nDismissed; f.nDismissedParticles += label(e - b); continue; }
        dropletRow r = makeRow(home, order.data() + b, e - b, o, dim, pb, d);
        if (Pstream::parRun()) packRow(rowBytes, r);
        else rows.push_back(std::move(r));
    }
    f.nDismissed = Pstream::reduceSum((long long)f.nDismissed);
    f.nDismissedParticles = Pstream::reduceSum((long long)f.nDismissedParticles);
    if (Pstream::parRun())
    {
        // the rows to the master, then in label order there
        std::vector<std::vector<char>> send(nP);
        send[0] = std::move(rowBytes);
        const auto recv = Pstream::allToAllBytes(send);
        if (Pstream::master())
            for (const auto& b : recv)
                for (const char* q = b.data(); q < b.data() + b.size();) rows.push_back(unpackRow(q));
    }
    std::sort(rows.begin(), rows.end(), [](const dropletRow& a, const dropletRow& b) { return a.minId < b.minId; });
    f.rows = std::move(rows);
    return f;
}

} // namespace sph
