#include "particleFields.H"

#include <cstring>

namespace sph
{

std::vector<particleFields::scalarField> particleFields::scalarFields()
{
    return {
        {"mass", &m, true}, {"x", &x, true}, {"y", &y, true}, {"z", &z, true},
        {"ux", &ux, true}, {"uy", &uy, true}, {"uz", &uz, true}, {"rho", &rho, true},
        {"ax", &ax, true}, {"ay", &ay, true}, {"az", &az, true}, {"drho", &drho, true},
        {"xp", &xp, false}, {"yp", &yp, false}, {"zp", &zp, false},
        {"uxp", &uxp, false}, {"uyp", &uyp, false}, {"uzp", &uzp, false},
        {"rhop", &rhop, false}, {"p", &p, false}, {"V", &V, false}};
}

std::vector<particleFields::intField> particleFields::intFields()
{
    return {{"kind", &kind}, {"phase", &phase}, {"patch", &patch}};
}

void particleFields::resize(std::size_t n)
{
    id.resize(n);
    for (auto& f : intFields()) f.data->resize(n);
    for (auto& f : scalarFields()) f.data->resize(n);
}

void particleFields::reserve(std::size_t n)
{
    id.reserve(n);
    for (auto& f : intFields()) f.data->reserve(n);
    for (auto& f : scalarFields()) f.data->reserve(n);
}

namespace
{
template<class T>
void permuteOne(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::vector<T>& tmp)
{
    // a gather then a copy, each element written by one thread: the same for any count
    const std::size_t n = order.size();
    tmp.resize(n);
    #pragma omp parallel for schedule(static) if (n > 4096)
    for (std::size_t i = 0; i < n; ++i) tmp[i] = v[order[i]];
    if (n == v.size()) { v.swap(tmp); return; }
    #pragma omp parallel for schedule(static) if (n > 4096)
    for (std::size_t i = 0; i < n; ++i) v[i] = tmp[i];
}
}

void particleFields::permute(const std::vector<std::uint32_t>& order)
{
    std::vector<label> tl;
    permuteOne(id, order, tl);
    std::vector<std::int32_t> ti;
    for (auto& f : intFields()) permuteOne(*f.data, order, ti);
    std::vector<scalar> ts;
    for (auto& f : scalarFields()) permuteOne(*f.data, order, ts);
}

std::size_t particleFields::appendCopy(std::size_t i)
{
    id.push_back(id[i]);
    for (auto& f : intFields()) f.data->push_back((*f.data)[i]);
    for (auto& f : scalarFields()) f.data->push_back((*f.data)[i]);
    return id.size() - 1;
}

namespace
{
template<class T>
void copyFrom(std::vector<T>& v, std::size_t n0, const std::vector<std::uint32_t>& src)
{
    const std::size_t n = src.size();
    #pragma omp parallel for schedule(static) if (n > 4096)
    for (std::size_t g = 0; g < n; ++g) v[n0 + g] = v[src[g]];
}
}

void particleFields::appendCopies(const std::vector<std::uint32_t>& src)
{
    const std::size_t n0 = size();
    resize(n0 + src.size());
    copyFrom(id, n0, src);
    for (auto& f : intFields()) copyFrom(*f.data, n0, src);
    for (auto& f : scalarFields()) copyFrom(*f.data, n0, src);
}

void particleFields::append(particleFields& other)
{
    id.insert(id.end(), other.id.begin(), other.id.end());
    auto mine = intFields();
    auto theirs = other.intFields();
    for (std::size_t f = 0; f < mine.size(); ++f)
        mine[f].data->insert(mine[f].data->end(), theirs[f].data->begin(), theirs[f].data->end());
    auto mineS = scalarFields();
    auto theirsS = other.scalarFields();
    for (std::size_t f = 0; f < mineS.size(); ++f)
        mineS[f].data->insert(mineS[f].data->end(), theirsS[f].data->begin(), theirsS[f].data->end());
}

void particleFields::pack(const std::vector<std::uint32_t>& idx, const std::vector<Vec3>& shift, std::vector<char>& buf)
{
    const std::size_t rb = bytesPerParticle(), o = buf.size();
    buf.resize(o + idx.size()*rb);
    const auto ints = intFields();
    const auto scalars = scalarFields();
    // which scalar fields are positions (shifted for a periodic image)
    std::vector<int> axis(scalars.size(), -1);
    for (std::size_t f = 0; f < scalars.size(); ++f)
    {
        const auto* d = scalars[f].data;
        axis[f] = (d == &x || d == &xp) ? 0 : ((d == &y || d == &yp) ? 1 : ((d == &z || d == &zp) ? 2 : -1));
    }
    char* q = buf.data() + o;
    for (std::size_t k = 0; k < idx.size(); ++k)
    {
        const std::uint32_t i = idx[k];
        std::memcpy(q, &id[i], sizeof(label)); q += sizeof(label);
        for (const auto& f : ints) { std::memcpy(q, &(*f.data)[i], sizeof(std::int32_t)); q += sizeof(std::int32_t); }
        for (std::size_t f = 0; f < scalars.size(); ++f)
        {
            scalar v = (*scalars[f].data)[i];
            if (axis[f] >= 0 && !shift.empty()) v += shift[k][axis[f]];
            std::memcpy(q, &v, sizeof(scalar)); q += sizeof(scalar);
        }
    }
}

std::size_t particleFields::unpackAppend(const std::vector<char>& buf)
{
    const std::size_t rb = bytesPerParticle(), n = buf.size()/rb, n0 = size();
    resize(n0 + n);
    auto ints = intFields();
    auto scalars = scalarFields();
    const char* q = buf.data();
    for (std::size_t k = 0; k < n; ++k)
    {
        const std::size_t i = n0 + k;
        std::memcpy(&id[i], q, sizeof(label)); q += sizeof(label);
        for (auto& f : ints) { std::memcpy(&(*f.data)[i], q, sizeof(std::int32_t)); q += sizeof(std::int32_t); }
        for (auto& f : scalars) { std::memcpy(&(*f.data)[i], q, sizeof(scalar)); q += sizeof(scalar); }
    }
    return n;
}

std::size_t particleFields::bytesPerParticle()
{
    return sizeof(label) + intFields().size()*sizeof(std::int32_t) + scalarFields().size()*sizeof(scalar);
}

} // namespace sph
