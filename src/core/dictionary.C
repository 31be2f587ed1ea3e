/*---------------------------------------------------------------------------*\
  sph4foam: OpenFOAM dictionaries (see dictionary.H).
  Reading is in dictionaryParser.C, the lexer in dictionaryTokeniser.C;
  this file holds lookups, typed conversions and writing.
\*---------------------------------------------------------------------------*/
#include "dictionary.H"
#include "dictionaryParser.H"
#include "dictionaryTokeniser.H"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace sph
{

namespace fs = std::filesystem;

// * * * * * * * * * * * * * * * Entry helpers * * * * * * * * * * * * * * //

std::unique_ptr<entry> cloneEntry(const entry& e)
{
    auto copy = std::make_unique<entry>();
    copy->keyword_ = e.keyword_;
    copy->tokens_ = e.tokens_;
    copy->where_ = e.where_;
    copy->isPattern_ = e.isPattern_;
    if (e.dict_)
    {
        copy->dict_ = std::make_unique<dictionary>(*e.dict_);
    }
    return copy;
}


void adoptEntry(dictionary& d, entry& e)
{
    if (!e.dict_) return;
    dictionary& sub = *e.dict_;
    sub.parent_ = &d;
    sub.name_ = d.name_ + "/" + e.keyword_;
    sub.scope_ = d.scopedKey(e.keyword_);
    sub.reparent();
}


// * * * * * * * * * * * * * * * Construction  * * * * * * * * * * * * * * //

dictionary::dictionary() = default;

dictionary::~dictionary() = default;


dictionary::dictionary(const dictionary& other)
:
    name_(other.name_),
    scope_(other.scope_),
    where_(other.where_),
    parent_(nullptr)
{
    for (const auto& e : other.entries_)
    {
        entries_.push_back(cloneEntry(*e));
    }
    reparent();
}


dictionary& dictionary::operator=(const dictionary& other)
{
    if (this != &other)
    {
        dictionary copy(other);
        *this = std::move(copy);
    }
    return *this;
}


dictionary::dictionary(dictionary&& other) noexcept
:
    name_(std::move(other.name_)),
    scope_(std::move(other.scope_)),
    where_(std::move(other.where_)),
    parent_(other.parent_),
    entries_(std::move(other.entries_))
{
    other.entriesChanged();
    reparent();
}


dictionary& dictionary::operator=(dictionary&& other) noexcept
{
    if (this != &other)
    {
        name_ = std::move(other.name_);
        scope_ = std::move(other.scope_);
        where_ = std::move(other.where_);
        parent_ = other.parent_;
        entries_ = std::move(other.entries_);
        entriesChanged();
        other.entriesChanged();
        reparent();
    }
    return *this;
}


void dictionary::updateIndex() const
{
    if (indexed_ > entries_.size()) entriesChanged();
    for (; indexed_ < entries_.size(); ++indexed_)
    {
        const entry& e = *entries_[indexed_];
        index_.emplace(e.keyword_, indexed_);
        if (e.isPattern_) patternPositions_.push_back(indexed_);
    }
}


void dictionary::entriesChanged() const
{
    index_.clear();
    patternPositions_.clear();
    indexed_ = 0;
}


std::unique_ptr<entry>* dictionary::findLiteral(const word& key)
{
    updateIndex();
    const auto it = index_.find(key);
    if (it == index_.end()) return nullptr;
    std::unique_ptr<entry>& e = entries_[it->second];
    if (e->keyword_ != key)
    {
        // entries_ changed without entriesChanged(): index afresh
        entriesChanged();
        return findLiteral(key);
    }
    return &e;
}


const entry* dictionary::findLiteral(const word& key) const
{
    std::unique_ptr<entry>* e = const_cast<dictionary*>(this)->findLiteral(key);
    return e ? e->get() : nullptr;
}


void dictionary::reparent()
{
    for (auto& e : entries_)
    {
        adoptEntry(*this, *e);
    }
}


fs::path caseDirectory(const fs::path& file)
{
    auto orDot = [](const fs::path& p) { return p.empty() ? fs::path(".") : p; };
    auto isTimeName = [](const std::string& n)
    {
        return !n.empty() && std::isdigit(static_cast<unsigned char>(n[0]));
    };

    const fs::path dir = file.parent_path();
    const std::string dirName = dir.filename().string();
    if (dirName == "system" || dirName == "constant" || isTimeName(dirName))
    {
        return orDot(dir.parent_path());
    }
    const fs::path up = dir.parent_path();
    const std::string upName = up.filename().string();
    if (!dirName.empty() && (upName == "constant" || isTimeName(upName)))
    {
        return orDot(up.parent_path());
    }
    if (const char* env = std::getenv("FOAM_CASE"))
    {
        return fs::path(env);
    }
    return fs::path(".");
}


dictionary dictionary::read(const fs::path& file)
{
    std::string text;
    if (!readTextFile(file, text))
    {
        fatalIOError("Cannot open file \"" + file.string() + "\"" + unreadableReason(file),
                     SourceLocation{file.string(), 0}, "");
    }
    return parse(text, file.string());
}


dictionary dictionary::parse(const std::string& text, const std::string& fileName)
{
    dictionary top;
    parseDictionaryText(top, text, fileName, caseDirectory(fileName));
    return top;
}


// * * * * * * * * * * * * * * * * * Lookup  * * * * * * * * * * * * * * * //

std::string dictionary::scopedKey(const word& key) const
{
    return scope_.empty() ? key : scope_ + "." + key;
}


const entry* dictionary::findEntry(const word& key) const
{
    if (const entry* e = findLiteral(key)) return e;
    for (auto it = patternPositions_.rbegin(); it != patternPositions_.rend(); ++it)
    {
        const entry& e = *entries_[*it];
        if (e.isPattern_ && patternMatches(e.keyword_, key)) return &e;
    }
    return nullptr;
}


bool dictionary::found(const word& key) const
{
    return findEntry(key) != nullptr;
}


bool dictionary::isDict(const word& key) const
{
    const entry* e = findEntry(key);
    return e && e->isDict();
}


std::vector<word> dictionary::toc() const
{
    std::vector<word> keys;
    for (const auto& e : entries_)
    {
        keys.push_back(e->keyword_);
    }
    return keys;
}


const entry& dictionary::lookupEntry(const word& key) const
{
    const entry* e = findEntry(key);
    if (!e)
    {
        fatalIOError("Entry '" + key + "' not found in dictionary \"" + name_ + "\"",
                     where_, scope_);
    }
    return *e;
}


const dictionary* dictionary::findDict(const word& key) const
{
    const entry* e = findEntry(key);
    return (e && e->isDict()) ? &e->dict() : nullptr;
}


const dictionary& dictionary::subDict(const word& key) const
{
    const entry& e = lookupEntry(key);
    if (!e.isDict())
    {
        fatalIOError("Entry '" + key + "' in dictionary \"" + name_
                     + "\" is not a sub-dictionary", e.location(), scopedKey(key));
    }
    return e.dict();
}


dictionary& dictionary::subDictOrAdd(const word& key)
{
    if (const entry* e = findEntry(key))
    {
        if (!e->isDict())
        {
            fatalIOError("Entry '" + key + "' in dictionary \"" + name_
                         + "\" is not a sub-dictionary", e->location(), scopedKey(key));
        }
        return const_cast<entry*>(e)->dict();
    }
    return setDict(key);
}


SourceLocation dictionary::location(const word& key) const
{
    const entry* e = findEntry(key);
    return e ? e->location() : where_;
}


namespace
{

//- How a scoped lookup searches: upwards or not, with pattern keywords or not
struct Search
{
    bool recursive;
    bool patterns;
};

const dictionary& topLevel(const dictionary& d)
{
    const dictionary* p = &d;
    while (p->parent()) p = p->parent();
    return *p;
}

const entry* findHere(const dictionary& d, const word& key, bool patterns)
{
    return patterns ? d.findEntry(key) : d.findLiteral(key);
}

//- Plain key: here, then (if recursive) in the enclosing dictionaries
const entry* findUpwards(const dictionary& d, const word& key, Search how)
{
    for (const dictionary* p = &d; p; p = how.recursive ? p->parent() : nullptr)
    {
        if (const entry* e = findHere(*p, key, how.patterns)) return e;
    }
    return nullptr;
}

const entry* findDotScoped(const dictionary& d, const word& key, Search how);

//- ".x", "..x", "...x": the first dot is this level, each further dot one up
const entry* findFromDots(const dictionary& d, const word& key, Search how)
{
    const dictionary* p = &d;
    std::size_t i = 1;
    for (; i < key.size() && key[i] == '.'; ++i)
    {
        if (!p->parent())
        {
            fatalIOError("No parent of current dictionary when searching for \""
                         + key.substr(1) + "\"", d.location(), d.scope());
        }
        p = p->parent();
    }
    return findDotScoped(*p, key.substr(i), how);
}

//- "a.b.c": a, then b in a, ... (never upwards, as OpenFOAM); falls back to
//  keywords that contain dots ("a.b" as one keyword, then "a.b.c")
const entry* findDotScoped(const dictionary& d, const word& key, Search how)
{
    const std::size_t dot = key.find('.');
    if (dot == std::string::npos) return findUpwards(d, key, how);

    how.recursive = false;
    if (dot == 0) return findFromDots(d, key, how);

    for (std::size_t end = dot; ; end = key.find('.', end + 1))
    {
        const entry* first = findUpwards(d, key.substr(0, end), how);
        if (end == std::string::npos) return first;
        if (first && first->isDict())
        {
            if (const entry* e = findDotScoped(first->dict(), key.substr(end), how)) return e;
        }
    }
}

//- "a/b", "../b", "/a/b": OpenFOAM's slash scoping
const entry* findSlashScoped(const dictionary& d, const word& key, Search how)
{
    const dictionary* p = (key[0] == '/') ? &topLevel(d) : &d;
    std::size_t start = (key[0] == '/') ? 1 : 0;
    while (true)
    {
        const std::size_t slash = key.find('/', start);
        const word part = key.substr(start, slash == std::string::npos ? slash : slash - start);
        if (slash == std::string::npos)
        {
            return (part.empty() || part == ".") ? nullptr : findHere(*p, part, how.patterns);
        }
        if (part == "..")
        {
            p = p->parent();
            if (!p) return nullptr;
        }
        else if (!part.empty() && part != ".")
        {
            const entry* sub = findHere(*p, part, how.patterns);
            if (!sub || !sub->isDict()) return nullptr;
            p = &sub->dict();
        }
        start = slash + 1;
    }
}

} // namespace


const entry* dictionary::findScoped(const word& scopedKey, bool recursive,
                                    bool patternMatch) const
{
    const Search how{recursive, patternMatch};
    if (scopedKey.empty()) return nullptr;
    if (scopedKey.find('/') != std::string::npos)
    {
        return findSlashScoped(*this, scopedKey, how);
    }
    if (scopedKey[0] == ':' || scopedKey[0] == '^')
    {
        return findDotScoped(topLevel(*this), scopedKey.substr(1), Search{false, patternMatch});
    }
    return findDotScoped(*this, scopedKey, how);
}


word dictionary::getWord(const word& key, const std::vector<word>& choices) const
{
    const word value = get<word>(key);
    if (std::find(choices.begin(), choices.end(), value) == choices.end())
    {
        fatalIOError("Unknown " + key + " '" + value + "'", location(key), scopedKey(key),
                     choices);
    }
    return value;
}


word dictionary::getWord(const word& key, const std::vector<word>& choices,
                         const word& deflt) const
{
    return found(key) ? getWord(key, choices) : deflt;
}


void dictionary::checkKeys(const std::vector<word>& allowed) const
{
    for (const auto& e : entries_)
    {
        const word& key = e->keyword_;
        if (key != "FoamFile" && std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        {
            fatalIOError("Unknown keyword '" + key + "' in dictionary \"" + name_ + "\"",
                         e->location(), scopedKey(key), allowed);
        }
    }
}


// * * * * * * * * * * * * * * * * Editing  * * * * * * * * * * * * * * * * //

namespace
{

//- Put 'e' in place of the entry with the same keyword, or append it
entry& putEntry(dictionary& d, std::unique_ptr<entry> e)
{
    std::unique_ptr<entry>* existing = d.findLiteral(e->keyword_);
    if (existing)
    {
        if ((*existing)->isPattern_ != e->isPattern_) d.entriesChanged();
        *existing = std::move(e);
    }
    else
    {
        d.entries_.push_back(std::move(e));
        existing = &d.entries_.back();
    }
    adoptEntry(d, **existing);
    return **existing;
}

} // namespace


void dictionary::set(const word& key, const std::string& valueText)
{
    auto e = std::make_unique<entry>();
    e->keyword_ = key;
    e->where_ = where_;
    e->tokens_ = tokenise(valueText, where_.file.empty() ? name_ : where_.file, where_.line);
    putEntry(*this, std::move(e));
}


dictionary& dictionary::setDict(const word& key, const dictionary& d)
{
    auto e = std::make_unique<entry>();
    e->keyword_ = key;
    e->where_ = d.where_.file.empty() ? where_ : d.where_;
    e->dict_ = std::make_unique<dictionary>(d);
    e->dict_->where_ = e->where_;
    return putEntry(*this, std::move(e)).dict();
}


bool dictionary::remove(const word& key)
{
    const auto it = std::find_if(entries_.begin(), entries_.end(),
        [&key](const std::unique_ptr<entry>& e) { return e->keyword_ == key; });
    if (it == entries_.end()) return false;
    entries_.erase(it);
    entriesChanged();
    return true;
}


// * * * * * * * * * * * * * * * * Writing  * * * * * * * * * * * * * * * * //

namespace
{

constexpr int keywordWidth = 16;   // OpenFOAM's entry indentation

std::string indentation(int level)
{
    return std::string(4 * std::max(level, 0), ' ');
}

std::string writtenKeyword(const entry& e)
{
    return e.isPattern() ? quoteString(e.keyword()) : e.keyword();
}

std::string entriesString(const dictionary& d, int level)
{
    std::string out;
    for (const auto& e : d.entries_)
    {
        out += toString(*e, level);
    }
    return out;
}

} // namespace


std::string toString(const entry& e, int indentLevel)
{
    const std::string indent = indentation(indentLevel);
    const std::string key = writtenKeyword(e);
    if (e.isDict())
    {
        return indent + key + "\n" + indent + "{\n"
             + entriesString(e.dict(), indentLevel + 1) + indent + "}\n";
    }
    const std::size_t width = keywordWidth;
    const std::size_t pad = key.size() < width ? width - key.size() : 1;
    return indent + key + std::string(pad, ' ') + writeTokens(e.tokens()) + ";\n";
}


std::string valueString(const entry& e)
{
    if (e.isDict())
    {
        return "{\n" + entriesString(e.dict(), 1) + "}\n";
    }
    return writeTokens(e.tokens());
}


std::string dictionary::toString(bool withHeader) const
{
    std::string out;
    for (const auto& e : entries_)
    {
        if (!withHeader && e->isDict() && e->keyword_ == "FoamFile") continue;
        if (!out.empty()) out += "\n";
        out += sph::toString(*e, 0);
    }
    return out;
}


bool dictionary::operator==(const dictionary& other) const
{
    if (entries_.size() != other.entries_.size()) return false;
    auto sameToken = [](const token& a, const token& b)
    {
        return a.type == b.type && a.text == b.text;
    };
    for (std::size_t i = 0; i < entries_.size(); ++i)
    {
        const entry& a = *entries_[i];
        const entry& b = *other.entries_[i];
        if (a.keyword_ != b.keyword_ || a.isPattern_ != b.isPattern_ || a.isDict() != b.isDict())
        {
            return false;
        }
        if (a.isDict() ? a.dict() != b.dict()
            : !std::equal(a.tokens_.begin(), a.tokens_.end(),
                          b.tokens_.begin(), b.tokens_.end(), sameToken))
        {
            return false;
        }
    }
    return true;
}


// * * * * * * * * * * * * * * * Conversions * * * * * * * * * * * * * * * //

bool readSwitch(const std::string& w)
{
    static const char* const trueWords[] = {"on", "yes", "true", "y", "t"};
    static const char* const falseWords[] = {"off", "no", "false", "n", "f", "none"};
    for (const char* t : trueWords)
    {
        if (w == t) return true;
    }
    for (const char* f : falseWords)
    {
        if (w == f) return false;
    }
    throw std::invalid_argument("'" + w + "' is not a switch "
                                "(on/off, yes/no, true/false, y/n, t/f, none)");
}


namespace
{

//- Walks the tokens of one entry; every error names the entry
class TokenReader
{
public:
    TokenReader(const entry& e, const dictionary& owner) : e_(e), owner_(owner) {}

    bool atEnd() const { return pos_ >= e_.tokens().size(); }
    const token* peek(std::size_t ahead = 0) const
    {
        return pos_ + ahead < e_.tokens().size() ? &e_.tokens()[pos_ + ahead] : nullptr;
    }
    const token& take(const std::string& expected)
    {
        if (atEnd()) wrongType(expected, nullptr);
        return e_.tokens()[pos_++];
    }
    bool peekPunct(char c, std::size_t ahead = 0) const
    {
        const token* t = peek(ahead);
        return t && isPunct(*t, c);
    }
    void expectPunct(char c, const std::string& context)
    {
        const token* t = peek();
        if (!t || !isPunct(*t, c))
        {
            fail("Expected '" + std::string(1, c) + "' " + context + ", found "
                 + (t ? describeToken(*t) : std::string("end of entry")));
        }
        ++pos_;
    }

    const word& keyword() const { return e_.keyword(); }

    [[noreturn]] void fail(const std::string& message) const
    {
        fatalIOError(message, e_.location(), owner_.scopedKey(e_.keyword()));
    }

    [[noreturn]] void wrongType(const std::string& expected, const token* found) const
    {
        fail("Wrong token type - expected " + expected + ", found "
             + (found ? describeToken(*found) : std::string("end of entry")));
    }

    //- Skip "[dims]" or "name [dims]" at the start (dimensioned entries).
    //  The closing ']' may be glued to a word, as in "[m^2/s]".
    void skipDimensions()
    {
        std::size_t open = std::string::npos;
        if (peekPunct('[')) open = 0;
        else if (peek() && peek()->type == token::Type::word && peekPunct('[', 1)) open = 1;
        if (open == std::string::npos) return;

        for (std::size_t i = pos_ + open + 1; i < e_.tokens().size(); ++i)
        {
            const token& t = e_.tokens()[i];
            const bool closes = isPunct(t, ']')
                || (t.type == token::Type::word && !t.text.empty() && t.text.back() == ']');
            if (closes)
            {
                pos_ = i + 1;
                return;
            }
        }
        fail("Missing ']' closing the dimensions of entry '" + e_.keyword() + "'");
    }

    void checkEnd() const
    {
        if (atEnd()) return;
        const std::size_t excess = e_.tokens().size() - pos_;
        std::vector<token> rest(e_.tokens().begin() + pos_, e_.tokens().end());
        fail("Entry '" + e_.keyword() + "' has " + std::to_string(excess)
             + " excess tokens in stream: " + writeTokens(rest));
    }

private:
    const entry& e_;
    const dictionary& owner_;
    std::size_t pos_ = 0;
};


//- A number as a scalar no larger in magnitude than 'largest' (every typed
//  read of a floating-point value comes here, so none can be inf or nan)
scalar readScalarValue(TokenReader& r, scalar largest = std::numeric_limits<scalar>::max())
{
    const token& t = r.take("scalar");
    if (t.type != token::Type::number) r.wrongType("scalar", &t);
    if (!(std::abs(t.number) <= largest))
    {
        std::ostringstream limit;
        limit << largest;
        r.fail("Number " + t.text + " of entry '" + r.keyword() + "' is out of range: "
               "its magnitude must be at most " + limit.str());
    }
    return t.number;
}

long long readIntegerValue(TokenReader& r, const std::string& typeName,
                           long long lo, long long hi)
{
    const token& t = r.take(typeName);
    if (t.type != token::Type::number || !t.isInteger) r.wrongType(typeName, &t);
    errno = 0;
    const long long value = std::strtoll(t.text.c_str(), nullptr, 10);
    if (errno == ERANGE || value < lo || value > hi)
    {
        r.fail("Wrong token type - expected " + typeName + ", found " + describeToken(t)
               + " (out of range)");
    }
    return value;
}

bool readBoolValue(TokenReader& r)
{
    const std::string expected = "bool (on/off, yes/no, true/false, y/n, none)";
    const token& t = r.take(expected);
    if (t.type == token::Type::number && t.isInteger) return t.number != 0;
    if (t.type != token::Type::word) r.wrongType(expected, &t);
    try
    {
        return readSwitch(t.text);
    }
    catch (const std::invalid_argument&)
    {
        r.wrongType(expected, &t);
    }
}

word readWordValue(TokenReader& r)
{
    const token& t = r.take("word");
    if (t.type != token::Type::word && t.type != token::Type::string) r.wrongType("word", &t);
    return t.text;
}

Vec3 readVec3Value(TokenReader& r)
{
    if (!r.peekPunct('(')) r.wrongType("vector (x y z)", r.peek());
    r.expectPunct('(', "opening the vector");
    Vec3 v;
    for (int i = 0; i < 3; ++i)
    {
        v[i] = readScalarValue(r);
    }
    r.expectPunct(')', "closing the vector (x y z): a vector has exactly 3 components");
    return v;
}


//- The reading of one value of type T
template<class T> struct ValueReader;

template<> struct ValueReader<scalar>
{
    static constexpr bool dimensioned = true;
    static scalar read(TokenReader& r) { return readScalarValue(r); }
};

template<> struct ValueReader<float>
{
    static constexpr bool dimensioned = true;
    static float read(TokenReader& r)
    {
        return static_cast<float>(readScalarValue(r, std::numeric_limits<float>::max()));
    }
};

template<> struct ValueReader<int>
{
    static constexpr bool dimensioned = true;
    static int read(TokenReader& r)
    {
        return static_cast<int>(readIntegerValue(r, "int", INT_MIN, INT_MAX));
    }
};

template<> struct ValueReader<label>
{
    static constexpr bool dimensioned = true;
    static label read(TokenReader& r)
    {
        return static_cast<label>(readIntegerValue(r, "label", LLONG_MIN, LLONG_MAX));
    }
};

template<> struct ValueReader<bool>
{
    static constexpr bool dimensioned = false;
    static bool read(TokenReader& r) { return readBoolValue(r); }
};

template<> struct ValueReader<word>
{
    static constexpr bool dimensioned = false;
    static word read(TokenReader& r) { return readWordValue(r); }
};

template<> struct ValueReader<Vec3>
{
    static constexpr bool dimensioned = true;
    static Vec3 read(TokenReader& r) { return readVec3Value(r); }
};

//- "(a b c)", "3(a b c)", "3{a}", each optionally after "List<T>"
template<class T> struct ValueReader<std::vector<T>>
{
    static constexpr bool dimensioned = ValueReader<T>::dimensioned;

    static std::vector<T> read(TokenReader& r)
    {
        const token* first = r.peek();
        if (first && first->type == token::Type::word && first->text.rfind("List<", 0) == 0)
        {
            r.take("list");
        }
        const token* count = r.peek();
        if (count && count->type == token::Type::number && count->isInteger
            && (r.peekPunct('(', 1) || r.peekPunct('{', 1)))
        {
            r.take("list size");
            return readCounted(r, *count);
        }
        if (!r.peekPunct('(')) r.wrongType("list", r.peek());
        return readItems(r);
    }

    static std::vector<T> readItems(TokenReader& r)
    {
        r.expectPunct('(', "opening the list");
        std::vector<T> items;
        while (!r.atEnd() && !r.peekPunct(')'))
        {
            items.push_back(ValueReader<T>::read(r));
        }
        r.expectPunct(')', "closing the list");
        return items;
    }

    static std::vector<T> readCounted(TokenReader& r, const token& count)
    {
        if (count.number < 0) r.fail("Negative list size " + count.text);
        const std::size_t n = static_cast<std::size_t>(count.number);
        if (r.peekPunct('{'))
        {
            r.expectPunct('{', "opening the uniform list");
            const T value = ValueReader<T>::read(r);
            r.expectPunct('}', "closing the uniform list");
            return std::vector<T>(n, value);
        }
        std::vector<T> items = readItems(r);
        if (items.size() != n)
        {
            r.fail("List size " + count.text + " does not match the "
                   + std::to_string(items.size()) + " elements given");
        }
        return items;
    }
};

} // namespace


template<class T>
T convertTokens(const entry& e, const dictionary& owner)
{
    TokenReader r(e, owner);
    if (e.isDict())
    {
        r.fail("Attempt to return dictionary entry '" + e.keyword() + "' as a primitive");
    }
    if (ValueReader<T>::dimensioned) r.skipDimensions();
    T value = ValueReader<T>::read(r);
    r.checkEnd();
    return value;
}

template scalar convertTokens<scalar>(const entry&, const dictionary&);
template float convertTokens<float>(const entry&, const dictionary&);
template int convertTokens<int>(const entry&, const dictionary&);
template label convertTokens<label>(const entry&, const dictionary&);
template bool convertTokens<bool>(const entry&, const dictionary&);
template word convertTokens<word>(const entry&, const dictionary&);
template Vec3 convertTokens<Vec3>(const entry&, const dictionary&);
template std::vector<scalar> convertTokens<std::vector<scalar>>(const entry&, const dictionary&);
template std::vector<label> convertTokens<std::vector<label>>(const entry&, const dictionary&);
template std::vector<word> convertTokens<std::vector<word>>(const entry&, const dictionary&);
template std::vector<Vec3> convertTokens<std::vector<Vec3>>(const entry&, const dictionary&);

} // namespace sph
