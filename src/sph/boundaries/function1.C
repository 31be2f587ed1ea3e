#include "function1.H"
#include "error.H"

#include <algorithm>
#include <cmath>

namespace sph
{

namespace
{

const std::vector<word> types{"constant", "linearRamp", "halfCosineRamp", "table"};

[[noreturn]] void bad(const dictionary& d, const word& key, const std::string& message)
{
    fatalIOError(message, d.location(key), d.scopedKey(key));
}

//- "((t f) ...)" or "N((t f) ...)" from tokens[i..]; advances i past the list
std::vector<std::pair<scalar, scalar>> readPairs(const std::vector<token>& tk, std::size_t& i,
                                                 const dictionary& d, const word& key)
{
    auto isP = [&](std::size_t j, char c)
    { return j < tk.size() && tk[j].type == token::Type::punctuation && tk[j].text[0] == c; };
    auto number = [&](std::size_t j)
    {
        if (j >= tk.size() || tk[j].type != token::Type::number)
            bad(d, key, "table: expected a number in ((t f) ...), found "
                        + (j < tk.size() ? "'" + tk[j].text + "'" : std::string("the end")));
        return tk[j].number;
    };
    long count = -1;
    if (i < tk.size() && tk[i].type == token::Type::number && tk[i].isInteger) count = long(tk[i++].number);
    if (!isP(i, '(')) bad(d, key, "table: expected a list ((t f) ...)");
    std::vector<std::pair<scalar, scalar>> out;
    for (++i; !isP(i, ')'); i += 4)
    {
        if (!isP(i, '(') || !isP(i + 3, ')'))
            bad(d, key, "table: each row must be a pair (t f)");
        out.emplace_back(number(i + 1), number(i + 2));
        if (out.size() > 1 && !(out.back().first > out[out.size() - 2].first))
            bad(d, key, msg() << "table: t must increase, " << out.back().first
                              << " follows " << out[out.size() - 2].first);
    }
    ++i;
    if (out.empty()) bad(d, key, "table: no rows");
    if (count >= 0 && std::size_t(count) != out.size())
        bad(d, key, msg() << "table: count " << count << " but " << out.size() << " rows");
    return out;
}

//- The tokens of an inline "{ ... }" block as a dictionary named key (lines kept)
dictionary blockDict(const dictionary& d, const entry& e, std::size_t first, std::size_t last)
{
    std::string text;
    int line = 1;
    for (std::size_t j = first; j < last; ++j)
    {
        const token& t = e.tokens()[j];
        for (; line < t.line; ++line) text += '\n';
        switch (t.type)
        {
            case token::Type::string:
            {
                text += '"';
                for (char c : t.text) text += (c == '"' || c == '\\') ? std::string{'\\', c} : std::string{c};
                text += '"';
                break;
            }
            case token::Type::verbatim: text += "#{" + t.text + "#}"; break;
            default: text += t.text;
        }
        text += ' ';
    }
    dictionary sub = dictionary::parse(text, e.location().file);
    sub.name_ = d.name() + "/" + e.keyword();
    sub.scope_ = d.scopedKey(e.keyword());
    sub.where_ = e.location();
    sub.reparent();
    return sub;
}

} // namespace


function1 function1::read(const dictionary& d, const word& key, scalar deflt)
{
    const entry* e = d.findEntry(key);
    if (!e) return function1(deflt);

    function1 f;
    const dictionary* coeffs = nullptr;
    dictionary inlineCoeffs;
    word type;
    if (e->isDict())
    {
        coeffs = &e->dict();
        type = coeffs->getWord("type", types);
    }
    else
    {
        const std::vector<token>& tk = e->tokens();
        if (tk.empty() || tk[0].type != token::Type::word) return function1(d.get<scalar>(key));
        type = tk[0].text;
        if (std::find(types.begin(), types.end(), type) == types.end())
            fatalIOError("Unknown " + key + " type '" + type + "'", d.location(key), d.scopedKey(key), types);
        std::size_t i = 1;
        if (type == "constant")
        {
            if (tk.size() != 2 || tk[1].type != token::Type::number)
                bad(d, key, "constant: expected one number, as '" + key + " constant 2.5;'");
            f.value_ = tk[1].number;
            i = 2;
        }
        else if (type == "table")
        {
            f.table_ = readPairs(tk, i, d, key);
        }
        else if (i < tk.size())
        {
            auto isP = [&](std::size_t j, const char* c)
            { return tk[j].type == token::Type::punctuation && tk[j].text == c; };
            if (!isP(i, "{")) bad(d, key, "expected '" + key + " " + type + " { start ..; duration ..; };'");
            std::size_t close = i + 1;
            for (int depth = 1; depth > 0; ++close) depth += isP(close, "{") - isP(close, "}");
            if (close != tk.size())
                bad(d, key, "tokens after the '}' of '" + key + " " + type + " { ... }' (missing ';' after '}'?)");
            inlineCoeffs = blockDict(d, *e, i + 1, close - 1);
            coeffs = &inlineCoeffs;
            i = tk.size();
        }
        else
        {
            coeffs = d.findDict(key + "Coeffs");
            if (!coeffs)
                bad(d, key, "expected '" + key + " " + type + " { start ..; duration ..; };' or a "
                            + key + "Coeffs dictionary");
        }
        if (i != tk.size()) bad(d, key, "tokens left over after the " + type + " value (missing ';'?)");
    }

    f.kind_ = type == "constant"     ? kind::constant
            : type == "linearRamp"   ? kind::linearRamp
            : type == "halfCosineRamp" ? kind::halfCosineRamp
            : kind::table;
    if (!coeffs) return f;                      // inline constant or table

    const bool dictForm = e->isDict();
    auto keys = [&](std::vector<word> k)
    {
        if (dictForm) k.push_back("type");
        coeffs->checkKeys(k);
    };
    switch (f.kind_)
    {
        case kind::constant:
            keys({"value"});
            f.value_ = coeffs->get<scalar>("value");
            break;
        case kind::table:
        {
            keys({"values"});
            std::size_t i = 0;
            const std::vector<token>& tk = coeffs->lookupEntry("values").tokens();
            f.table_ = readPairs(tk, i, *coeffs, "values");
            if (i != tk.size()) bad(*coeffs, "values", "tokens left over after the table");
            break;
        }
        default:
            keys({"start", "duration"});
            f.start_ = coeffs->getOrDefault<scalar>("start", 0);
            f.duration_ = coeffs->get<scalar>("duration");
            if (!(f.duration_ > 0))
                bad(*coeffs, "duration", msg() << "duration must be positive, not " << f.duration_);
    }
    return f;
}


scalar function1::value(scalar t) const
{
    switch (kind_)
    {
        case kind::constant: return value_;
        case kind::linearRamp: return std::clamp((t - start_)/duration_, scalar(0), scalar(1));
        case kind::halfCosineRamp:
        {
            const scalar s = std::clamp((t - start_)/duration_, scalar(0), scalar(1));
            return 0.5*(1 - std::cos(3.14159265358979323846*s));
        }
        case kind::table:
        {
            if (t <= table_.front().first) return table_.front().second;
            if (t >= table_.back().first) return table_.back().second;
            const auto hi = std::upper_bound(table_.begin(), table_.end(), t,
                                             [](scalar v, const auto& p) { return v < p.first; });
            const auto lo = hi - 1;
            return lo->second + (hi->second - lo->second)*(t - lo->first)/(hi->first - lo->first);
        }
    }
    return value_;
}

} // namespace sph
