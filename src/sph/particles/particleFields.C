#include "particleFields.H"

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
    tmp.resize(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) tmp[i] = v[order[i]];
    std::copy(tmp.begin(), tmp.end(), v.begin());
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

std::size_t particleFields::bytesPerParticle()
{
    return sizeof(label) + intFields().size()*sizeof(std::int32_t) + scalarFields().size()*sizeof(scalar);
}

} // namespace sph
