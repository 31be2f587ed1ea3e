#include "dropletLabelling.H"
#include "clusterLabelling.H"
#include "error.H"
#include "Pstream.H"

#include <openssl/evp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

namespace sph
{

namespace
{

constexpr scalar pi = 3.14159265358979323846;

//- A particle of the phase (or of the intactLength patch: anchor) as it travels between ranks
struct dropletParticle
{
    label id = 0, label_ = 0;
    scalar x = 0, y = 0, z = 0, ux = 0, uy = 0, uz = 0, m = 0, V = 0;
    std::int32_t touch = 0, anchor = 0;
    Vec3 pos() const { return Vec3(x, y, z); }
};

template<class T>
std::vector<char> toBytes(const std::vector<T>& v)
{
    std::vector<char> b(v.size()*sizeof(T));
    if (!b.empty()) std::memcpy(b.data(), v.data(), b.size());
    return b;
}

template<class T>
std::vector<T> fromBytes(const std::vector<char>& b)
{
    std::vector<T> v(b.size()/sizeof(T));
    if (!v.empty()) std::memcpy(v.data(), b.data(), v.size()*sizeof(T));
    return v;
}

//- Equivalent diameter of a volume (2D: of an area per unit depth)
scalar equivalentDiameter(scalar V, int dim)
{
    return dim == 2 ? std::sqrt(4*V/pi) : std::cbrt(6*V/pi);
}

//- One cluster's row from its particles sorted by id (the order of every sum)
dropletRow makeRow(const dropletParticle* p, std::size_t n, const dropletOptions& o, int dim)
{
    dropletRow r;
    r.minId = p[0].id;
    r.n = label(n);
    Vec3 mx, mu;
    for (std::size_t k = 0; k < n; ++k)
    {
        r.V += p[k].V;
        r.M += p[k].m;
        mx += p[k].m*p[k].pos();
        mu += p[k].m*Vec3(p[k].ux, p[k].uy, p[k].uz);
        r.touches = r.touches || p[k].touch;
        r.ids.push_back(p[k].id);
    }
    r.centre = mx/r.M;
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
        Vec3 rel = p[k].pos() - r.centre;
        if (dim == 2) rel.z = 0;
        if (dot(rel, rel) <= R2) inside += p[k].V;
        const scalar s = dot(p[k].pos(), a);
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
    putBytes(b, r.sMin); putBytes(b, r.sMax); putBytes(b, r.key);
    for (label id : r.ids) putBytes(b, id);
}

dropletRow unpackRow(const char*& q)
{
    dropletRow r;
    r.minId = getBytes<label>(q); r.n = getBytes<label>(q); r.V = getBytes<scalar>(q); r.M = getBytes<scalar>(q);
    r.d = getBytes<scalar>(q); r.sphericity = getBytes<scalar>(q); r.centre = getBytes<Vec3>(q);
    r.U = getBytes<Vec3>(q); r.touches = getBytes<bool>(q); r.sMin = getBytes<scalar>(q);
    r.sMax = getBytes<scalar>(q); r.key = getBytes<std::array<char, 32>>(q);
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
                             scalar d, int dim)
{
    const int nP = Pstream::nProcs(), me = Pstream::myProcNo();
    const scalar inf = std::numeric_limits<scalar>::infinity();
    std::vector<double> box{inf, inf, inf, -inf, -inf, -inf};
    for (const auto* set : {&liquid, &anchors})
        for (const auto& p : *set)
            for (int k = 0; k < 3; ++k) { box[k] = std::min(box[k], p.pos()[k]); box[3 + k] = std::max(box[3 + k], p.pos()[k]); }
    const std::vector<double> boxes = Pstream::allGather(box);
    auto near = [&](const dropletParticle& p, int r)
    {
        for (int k = 0; k < dim; ++k)
            if (p.pos()[k] < boxes[6*r + k] - d || p.pos()[k] > boxes[6*r + 3 + k] + d) return false;
        return true;
    };
    ghostExchange g;
    g.sent.resize(nP);
    std::vector<std::vector<char>> send(nP);
    const std::size_t nLiquid = liquid.size(), nAnchor = anchors.size();
    for (int r = 0; r < nP; ++r)
    {
        if (r == me) continue;
        std::vector<dropletParticle> out;
        for (std::size_t i = 0; i < nLiquid; ++i)
            if (near(liquid[i], r)) { g.sent[r].push_back(std::uint32_t(i)); out.push_back(liquid[i]); }
        for (std::size_t i = 0; i < nAnchor; ++i) if (near(anchors[i], r)) out.push_back(anchors[i]);
        send[r] = toBytes(out);
    }
    const auto recv = Pstream::allToAllBytes(send);
    g.ghostStart.assign(nP + 1, liquid.size());
    for (int r = 0; r < nP; ++r)
    {
        g.ghostStart[r] = liquid.size();
        for (const auto& p : fromBytes<dropletParticle>(recv[r]))
            (p.anchor ? anchors : liquid).push_back(p);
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
        std::vector<std::vector<char>> send(nP);
        for (int r = 0; r < nP; ++r)
        {
            std::vector<label> v;
            for (std::uint32_t i : g.sent[r]) v.push_back(lab[comp[i]]);
            for (std::size_t i = g.ghostStart[r]; i < g.ghostStart[r + 1]; ++i) v.push_back(lab[comp[i]]);
            send[r] = toBytes(v);
        }
        const auto recv = Pstream::allToAllBytes(send);
        long long changed = 0;
        auto lower = [&](std::size_t i, label v)
        {
            if (v < lab[comp[i]]) { lab[comp[i]] = v; ++changed; }
        };
        for (int r = 0; r < nP; ++r)
        {
            const std::vector<label> v = fromBytes<label>(recv[r]);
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

dropletFrame labelDroplets(const runState& s, const dropletOptions& o)
{
    const int dim = s.model.dim, nP = Pstream::nProcs();
    const scalar d = o.connectionDistance*s.model.dx;
    std::vector<dropletParticle> liquid, anchors;
    const particleFields& P = s.P;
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
    if (Pstream::parRun()) g = exchangeGhosts(liquid, anchors, d, dim);

    // local components, labelled by their smallest id, then merged over the ranks
    const std::vector<Vec3> x = positions(liquid);
    const pointBins bins(x, d, dim);
    std::uint32_t nComp = 0;
    const std::vector<std::uint32_t> comp = connectedComponents(bins, liquid.size(), nComp);
    std::vector<label> lab(nComp, std::numeric_limits<label>::max());
    for (std::size_t i = 0; i < liquid.size(); ++i) lab[comp[i]] = std::min(lab[comp[i]], liquid[i].id);
    if (Pstream::parRun()) mergeLabels(g, comp, lab);
    if (o.patch >= 0)
    {
        const std::vector<Vec3> xa = positions(anchors);
        const pointBins anchorBins(xa, d, dim);
        for (std::size_t i = 0; i < nOwnLiquid; ++i)
            anchorBins.forNear(x[i], [&](std::uint32_t) { liquid[i].touch = 1; });
    }

    // every cluster's particles to its home rank (label mod nProcs)
    std::vector<std::vector<dropletParticle>> out(nP);
    for (std::size_t i = 0; i < nOwnLiquid; ++i)
    {
        liquid[i].label_ = lab[comp[i]];
        out[std::size_t(liquid[i].label_ % nP)].push_back(liquid[i]);
    }
    std::vector<dropletParticle> home;
    if (Pstream::parRun())
    {
        std::vector<std::vector<char>> send(nP);
        for (int r = 0; r < nP; ++r) send[r] = toBytes(out[r]);
        for (const auto& b : Pstream::allToAllBytes(send))
        {
            const auto v = fromBytes<dropletParticle>(b);
            home.insert(home.end(), v.begin(), v.end());
        }
    }
    else home = std::move(out[0]);
    std::sort(home.begin(), home.end(), [](const dropletParticle& a, const dropletParticle& b)
              { return a.label_ != b.label_ ? a.label_ < b.label_ : a.id < b.id; });

    dropletFrame f;
    std::vector<char> rowBytes;
    std::vector<dropletRow> rows;
    for (std::size_t b = 0, e = 0; b < home.size(); b = e)
    {
        while (e < home.size() && home[e].label_ == home[b].label_) ++e;
        if (label(e - b) < o.minParticles) { ++f.nDismissed; f.nDismissedParticles += label(e - b); continue; }
        dropletRow r = makeRow(home.data() + b, e - b, o, dim);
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

namespace sph
{

dropletOptions dropletOptions::read(const dictionary& d, bool withIntactLength)
{
    dropletOptions o;
    o.dict_ = d;
    o.phaseName = d.get<word>("phase");
    o.connectionDistance = d.getOrDefault<scalar>("connectionDistance", 1.5);
    if (!(o.connectionDistance > 0) || o.connectionDistance > 100)
        fatalIOError("connectionDistance is the largest distance of two connected particles in units of dx: "
                     "give a value in (0, 100], e.g. 1.5", d.location("connectionDistance"),
                     d.scopedKey("connectionDistance"));
    o.minParticles = d.getOrDefault<label>("minParticles", 5);
    if (o.minParticles < 1)
        fatalIOError("minParticles is the smallest particle count of a droplet: give a whole number >= 1 "
                     "(1 keeps every cluster)", d.location("minParticles"), d.scopedKey("minParticles"));
    if (withIntactLength && d.found("intactLength"))
    {
        const dictionary& il = d.subDict("intactLength");
        il.checkKeys({"patch", "region", "axis"});
        o.intact = true;
        if (il.found("patch") == il.isDict("region"))
            fatalIOError("intactLength needs one of 'patch NAME;' (a wall or open boundary of "
                         "system/sphSetParticlesDict) or 'region { type ...; }' (a geometry), not both",
                         il.location(), il.scopedKey(il.found("patch") ? "patch" : "region"));
        if (il.found("patch")) o.patchName = il.get<word>("patch");
        o.axis = il.get<Vec3>("axis");
        if (!(mag(o.axis) > 0) || !std::isfinite(mag(o.axis)))
            fatalIOError("axis is the direction along which the intact length is measured: give a non-zero "
                         "vector, e.g. (0 0 1)", il.location("axis"), il.scopedKey("axis"));
    }
    return o;
}

void dropletOptions::resolve(const sphModel& model)
{
    phase = model.phaseIndex(phaseName);
    if (phase < 0)
    {
        std::vector<std::string> names;
        for (const auto& ph : model.phases) names.push_back(ph.name);
        fatalIOError("phase '" + phaseName + "' is not a phase of constant/phaseProperties",
                     dict_.location("phase"), dict_.scopedKey("phase"), names);
    }
    if (!intact) return;
    const dictionary& il = dict_.subDict("intactLength");
    if (!patchName.empty())
    {
        patch = model.patchIndex(patchName);
        if (patch < 0)
            fatalIOError("patch '" + patchName + "' is not a wall or open boundary of system/sphSetParticlesDict",
                         il.location("patch"), il.scopedKey("patch"), model.patchNames());
    }
    else region = std::shared_ptr<geometry>(geometry::New(il.subDict("region"), model.dim));
}

} // namespace sph
