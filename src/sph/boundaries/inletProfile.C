#include "inletProfile.H"
#include "error.H"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>
#include <sstream>

namespace sph
{

namespace
{

constexpr scalar pi = 3.14159265358979323846;
constexpr scalar kappa = 0.41;

//- Reichardt's law of the wall u+(y+)
scalar uPlus(scalar yp)
{
    return std::log(1 + kappa*yp)/kappa + 7.8*(1 - std::exp(-yp/11) - yp/11*std::exp(-yp/3));
}

//- 8-point Gauss-Legendre rule on [0, 1] (Newton on the Legendre recurrence)
struct gaussRule { scalar x[8], w[8]; };
const gaussRule& gauss8()
{
    static const gaussRule rule = []
    {
        gaussRule g;
        const int m = 8;
        for (int i = 0; i < m; ++i)
        {
            scalar z = std::cos(pi*(i + 0.75)/(m + 0.5)), dp = 1;
            for (int it = 0; it < 100; ++it)
            {
                scalar p0 = 1, p1 = z;
                for (int k = 2; k <= m; ++k)
                {
                    const scalar p2 = ((2*k - 1)*z*p1 - (k - 1)*p0)/k;
                    p0 = p1;
                    p1 = p2;
                }
                dp = m*(z*p1 - p0)/(z*z - 1);
                const scalar dz = p1/dp;
                z -= dz;
                if (std::abs(dz) < 1e-16) break;
            }
            g.x[i] = 0.5*(1 + z);
            g.w[i] = 1/((1 - z*z)*dp*dp);
        }
        return g;
    }();
    return rule;
}

template<class F> scalar integrate(const F& f, scalar a, scalar b)
{
    const gaussRule& g = gauss8();
    scalar s = 0;
    for (int i = 0; i < 8; ++i) s += g.w[i]*f(a + (b - a)*g.x[i]);
    return (b - a)*s;
}

//- int_0^delta f(y) dy on dyadic panels towards y = 0 (a wall)
template<class F> scalar wallIntegral(const F& f, scalar delta)
{
    scalar s = integrate(f, 0, std::ldexp(delta, -60));
    for (int j = 0; j < 60; ++j) s += integrate(f, std::ldexp(delta, -j - 1), std::ldexp(delta, -j));
    return s;
}

Vec3 cross(const Vec3& a, const Vec3& b)
{
    return {a.y*b.z - a.z*b.y, a.z*b.x - a.x*b.z, a.x*b.y - a.y*b.x};
}

scalar positive(const dictionary& d, const word& key, scalar v)
{
    if (!(v > 0)) fatalIOError(msg() << key << " must be positive, not " << v, d.location(key), d.scopedKey(key));
    return v;
}

std::filesystem::path resolve(const std::string& name, const std::filesystem::path& caseDir)
{
    for (const std::string tag : {"<constant>", "<case>"})
    {
        if (name.compare(0, tag.size(), tag) == 0)
        {
            std::string rest = name.substr(tag.size());
            while (!rest.empty() && rest[0] == '/') rest.erase(0, 1);
            return (tag == "<case>" ? caseDir : caseDir/"constant")/rest;
        }
    }
    const std::filesystem::path p(name);
    return p.is_absolute() ? p : caseDir/p;
}

} // namespace


inletProfile inletProfile::read(const dictionary& d, const patchFootprint& fp, scalar nu,
                                const std::filesystem::path& caseDir)
{
    inletProfile p;
    p.fp_ = fp;
    const word type = d.getWord("type", {"uniform", "laminar", "turbulent", "table"});
    p.kind_ = type == "uniform" ? kind::uniform : type == "laminar" ? kind::laminar
            : type == "turbulent" ? kind::turbulent : kind::table;

    // the 1D profile domain
    using shape = patchFootprint::shape;
    p.axisymmetric_ = fp.dim == 3 && fp.type != shape::rectangle;
    p.wallLo_ = fp.type == shape::annulus;
    p.qLo_ = p.wallLo_ ? fp.innerRadius : 0;
    p.qHi_ = fp.type == shape::rectangle ? fp.halfA : fp.type == shape::disc ? fp.radius : fp.outerRadius;
    const scalar Ri = p.qLo_, Ro = p.qHi_;
    p.qSplit_ = !p.wallLo_ ? 0 : p.axisymmetric_ ? std::sqrt((Ro*Ro - Ri*Ri)/(2*std::log(Ro/Ri))) : 0.5*(Ri + Ro);
    const scalar W = p.axisymmetric_ ? 0.5*(Ro*Ro - Ri*Ri) : Ro - Ri;   // int w dq
    auto w = [&](scalar q) { return p.axisymmetric_ ? q : 1; };
    auto readMean = [&] { return positive(d, "mean", d.get<scalar>("mean")); };

    if (p.kind_ == kind::uniform || p.kind_ == kind::laminar)
    {
        d.checkKeys({"type", "mean", "fluctuations"});
        p.mean_ = readMean();
    }
    else if (p.kind_ == kind::turbulent)
    {
        p.logLaw_ = d.getWord("law", {"powerLaw", "logLaw"}) == "logLaw";
        if (p.logLaw_) d.checkKeys({"type", "mean", "law", "fluctuations"});
        else d.checkKeys({"type", "mean", "law", "n", "fluctuations"});
        p.mean_ = readMean();
        const scalar dOut = Ro - p.qSplit_, dIn = p.qSplit_ - Ri;
        if (!p.logLaw_)
        {
            // int_0^delta (y/delta)^(1/n) w(q_wall -+ y) dy in closed form
            const scalar n = p.n_ = positive(d, "n", d.getOrDefault<scalar>("n", 7));
            auto side = [&](scalar qw, scalar s, scalar delta)
            { return delta*(n/(n + 1)*w(qw) + (p.axisymmetric_ ? s*delta*n/(2*n + 1) : 0)); };
            p.uc_ = p.mean_*W/(side(Ro, -1, dOut) + (p.wallLo_ ? side(Ri, 1, dIn) : 0));
        }
        else
        {
            if (!(nu > 0))
                fatalIOError(msg() << "law logLaw needs the kinematic viscosity nu of the phase, positive, not " << nu,
                             d.location("law"), d.scopedKey("law"));
            p.nu_ = nu;
            auto meanAt = [&](scalar ut)
            {
                auto side = [&](scalar qw, scalar s, scalar delta)
                { return wallIntegral([&](scalar y) { return uPlus(y*ut/nu)*w(qw + s*y); }, delta); };
                return ut*(side(Ro, -1, dOut) + (p.wallLo_ ? side(Ri, 1, dIn) : 0))/W;
            };
            scalar lo = 0, hi = p.mean_;
            while (meanAt(hi) < p.mean_) { lo = hi; hi *= 2; }
            for (int it = 0; it < 200 && hi - lo > 1e-15*hi; ++it)
            {
                const scalar mid = 0.5*(lo + hi);
                (meanAt(mid) < p.mean_ ? lo : hi) = mid;
            }
            p.uTau_ = 0.5*(lo + hi);
        }
    }
    else
    {
        d.checkKeys({"type", "mean", "file", "coordinate", "normalise", "fluctuations"});
        const std::vector<word> coords = fp.dim == 2 ? std::vector<word>{"r", "eta"}
            : fp.type == shape::rectangle ? std::vector<word>{"eta"} : std::vector<word>{"r"};
        p.tableEta_ = d.getWord("coordinate", coords, fp.type == shape::rectangle ? "eta" : "r") == "eta";

        const std::filesystem::path file = resolve(d.get<word>("file"), caseDir);
        std::ifstream is(file);
        if (!is) fatalIOError("Cannot open the table file " + file.string(), d.location("file"), d.scopedKey("file"));
        std::string line;
        for (int lineNo = 1; std::getline(is, line); ++lineNo)
        {
            line = line.substr(0, std::min(line.find('#'), line.find("//")));
            std::replace(line.begin(), line.end(), ',', ' ');
            std::istringstream ls(line);
            scalar c, u;
            std::string extra;
            if (!(ls >> c)) { if (ls.eof()) continue; }
            else if (ls >> u && !(ls >> extra))
            {
                if (!p.tableC_.empty() && !(c > p.tableC_.back()))
                    fatalIOError(msg() << "table coordinates must increase: " << c << " follows " << p.tableC_.back(),
                                 SourceLocation{file.string(), lineNo}, d.scopedKey("file"));
                p.tableC_.push_back(c);
                p.tableU_.push_back(u);
                continue;
            }
            fatalIOError("expected two numbers (coordinate U), found '" + line + "'",
                         SourceLocation{file.string(), lineNo}, d.scopedKey("file"));
        }
        if (p.tableC_.size() < 2)
            fatalIOError("the table needs at least two rows (coordinate U): " + file.string(),
                         d.location("file"), d.scopedKey("file"));

        // exact area mean of the piecewise-linear table (panels split at its nodes)
        std::vector<std::pair<scalar, scalar>> spans{{Ri, Ro}};
        if (p.tableEta_) spans = p.wallLo_ ? decltype(spans){{-Ro, -Ri}, {Ri, Ro}} : decltype(spans){{-Ro, Ro}};
        const bool weighted = p.axisymmetric_ && !p.tableEta_;
        scalar sum = 0, area = 0;
        for (const auto& [a, b] : spans)
        {
            std::vector<scalar> cuts{a};
            for (scalar c : p.tableC_) if (c > a && c < b) cuts.push_back(c);
            cuts.push_back(b);
            for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
            {
                sum += integrate([&](scalar c) { return p.tableValue(c)*(weighted ? c : 1); }, cuts[i], cuts[i + 1]);
                area += integrate([&](scalar c) { return weighted ? c : 1; }, cuts[i], cuts[i + 1]);
            }
        }
        const scalar tableMean = sum/area;
        if (d.getOrDefault<bool>("normalise", true))
        {
            p.mean_ = readMean();
            if (!(tableMean > 0))
                fatalIOError(msg() << "cannot normalise the table " << file.string() << ": its area mean is " << tableMean,
                             d.location("file"), d.scopedKey("file"));
            p.tableScale_ = p.mean_/tableMean;
        }
        else
        {
            if (d.found("mean"))
                fatalIOError(msg() << "with normalise no the mean is the table's own (" << tableMean
                                   << "): remove mean, or set normalise yes", d.location("mean"), d.scopedKey("mean"));
            if (!(tableMean > 0))
                fatalIOError(msg() << "the area mean of the table " << file.string() << " must be positive, not "
                                   << tableMean, d.location("file"), d.scopedKey("file"));
            p.mean_ = tableMean;
        }
    }

    if (d.found("fluctuations"))
    {
        const dictionary& f = d.subDict("fluctuations");
        f.checkKeys({"intensity", "lengthScale", "modes", "seed"});
        const scalar I = f.get<scalar>("intensity");
        if (!(I >= 0))
            fatalIOError(msg() << "intensity must be >= 0, not " << I, f.location("intensity"), f.scopedKey("intensity"));
        const scalar L = positive(f, "lengthScale", f.get<scalar>("lengthScale"));
        const label N = f.getOrDefault<label>("modes", 64);
        if (N < 1) fatalIOError(msg() << "modes must be >= 1, not " << N, f.location("modes"), f.scopedKey("modes"));
        std::mt19937_64 gen(std::uint64_t(f.getOrDefault<label>("seed", 1)));
        auto uniform = [&] { return scalar(gen() >> 11)*0x1.0p-53; };       // [0, 1)
        auto normal = [&]
        {
            const scalar u1 = 1 - uniform(), u2 = uniform();
            return std::sqrt(-2*std::log(u1))*std::cos(2*pi*u2);
        };
        const scalar ke = 0.747/L, kp = 1.55*ke, dlnk = std::log(64.0)/N;
        scalar sumQ2 = 0;
        for (label i = 0; i < N; ++i)
        {
            mode m;
            const scalar k = kp/8*std::exp((i + uniform())*dlnk), kk = k/ke;
            m.amplitude = std::pow(kk, 4)/std::pow(1 + kk*kk, 17.0/6)*k;   // q^2 for now
            sumQ2 += m.amplitude;
            if (fp.dim == 2)
            {
                const scalar phi = 2*pi*uniform();
                m.k = k*Vec3(std::cos(phi), std::sin(phi), 0);
                m.sigma = Vec3(-std::sin(phi), std::cos(phi), 0);
            }
            else
            {
                const scalar z = 2*uniform() - 1, phi = 2*pi*uniform(), s = std::sqrt(1 - z*z);
                const Vec3 dir(s*std::cos(phi), s*std::sin(phi), z);
                Vec3 p1 = cross(dir, std::abs(dir.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0));
                p1 = p1/mag(p1);
                const Vec3 p2 = cross(dir, p1);
                const scalar alpha = 2*pi*uniform();
                m.k = k*dir;
                m.sigma = std::cos(alpha)*p1 + std::sin(alpha)*p2;
            }
            m.phase = 2*pi*uniform();
            m.omega = I*p.mean_*k*normal();
            p.modes_.push_back(m);
        }
        for (mode& m : p.modes_) m.amplitude = std::sqrt(2*m.amplitude/sumQ2)*I*p.mean_;
        if (I == 0) p.modes_.clear();
    }
    return p;
}


scalar inletProfile::q(const Vec3& x) const
{
    return std::clamp(axisymmetric_ ? fp_.r(x) : std::abs(fp_.eta(x)), qLo_, qHi_);
}


void inletProfile::wallDistance(scalar qq, scalar& y, scalar& delta) const
{
    if (wallLo_ && qq < qSplit_) { y = qq - qLo_; delta = qSplit_ - qLo_; }
    else { y = qHi_ - qq; delta = qHi_ - qSplit_; }
}


scalar inletProfile::tableValue(scalar c) const
{
    if (c <= tableC_.front()) return tableU_.front();
    if (c >= tableC_.back()) return tableU_.back();
    const std::size_t i = std::upper_bound(tableC_.begin(), tableC_.end(), c) - tableC_.begin();
    return tableU_[i - 1] + (tableU_[i] - tableU_[i - 1])*(c - tableC_[i - 1])/(tableC_[i] - tableC_[i - 1]);
}


scalar inletProfile::meanNormal(const Vec3& x) const
{
    const scalar qq = q(x);
    switch (kind_)
    {
        case kind::uniform: return mean_;
        case kind::laminar:
        {
            if (!axisymmetric_)
            {
                const scalar mid = wallLo_ ? 0.5*(qLo_ + qHi_) : 0, b = wallLo_ ? 0.5*(qHi_ - qLo_) : qHi_;
                const scalar e = (qq - mid)/b;
                return 1.5*mean_*(1 - e*e);
            }
            const scalar Ro2 = qHi_*qHi_;
            if (!wallLo_) return 2*mean_*(1 - qq*qq/Ro2);
            const scalar Ri2 = qLo_*qLo_, lam = std::log(qHi_/qLo_);
            return 2*mean_*(Ro2 - qq*qq - (Ro2 - Ri2)*std::log(qHi_/qq)/lam)/(Ro2 + Ri2 - (Ro2 - Ri2)/lam);
        }
        case kind::turbulent:
        {
            scalar y, delta;
            wallDistance(qq, y, delta);
            return logLaw_ ? uTau_*uPlus(y*uTau_/nu_) : uc_*std::pow(y/delta, 1/n_);
        }
        case kind::table:
        {
            if (!tableEta_) return tableScale_*tableValue(qq);
            const scalar e = fp_.eta(x);
            return tableScale_*tableValue(e < 0 ? -qq : qq);
        }
    }
    return 0;
}


Vec3 inletProfile::fluctuation(const Vec3& x, scalar t) const
{
    Vec3 u;
    const Vec3 xc = x - fp_.centre - (mean_*t)*fp_.normal;
    for (const mode& m : modes_) u += (m.amplitude*std::cos(dot(m.k, xc) + m.phase + m.omega*t))*m.sigma;
    return u;
}


Vec3 inletProfile::velocity(const Vec3& x, scalar t, scalar ramp) const
{
    Vec3 u = meanNormal(x)*fp_.normal;
    if (!modes_.empty()) u += fluctuation(x, t);
    return ramp*u;
}


std::string inletProfile::describe() const
{
    static const char* names[] = {"uniform", "laminar", "turbulent", "table"};
    msg m;
    m << names[int(kind_)];
    if (kind_ == kind::turbulent) m << (logLaw_ ? " (logLaw, u_tau " : " (powerLaw, n ") << (logLaw_ ? uTau_ : n_) << ")";
    m << " profile on a " << fp_.dim << "D " << fp_.shapeName() << ", mean " << mean_;
    if (kind_ == kind::laminar || kind_ == kind::turbulent)
        m << (axisymmetric_ ? (wallLo_ ? ": annular duct" : ": pipe")
             : wallLo_ ? ": a channel in each slot (2D; the axisymmetric annulus formulas do not apply)" : ": channel");
    if (!modes_.empty()) m << ", fluctuations on " << modes_.size() << " modes";
    return m.str();
}

} // namespace sph
