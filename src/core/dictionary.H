/*---------------------------------------------------------------------------*\
  sph4foam: OpenFOAM dictionaries, read and expanded as OpenFOAM does.

Description
    Reads what OpenFOAM users write in case dictionaries:
      - the FoamFile header (kept as sub-dictionary "FoamFile")
      - nested dictionaries, lists "(a b c)", counted lists "3(a b c)", "List<scalar> 3(...)",
        vectors "(0 -9.81 0)", uniform lists "3{0}"
      - dimensioned entries: "nu [0 2 -1 0 0 0 0] 1e-6;", "nu nu [0 2 -1 0 0 0 0] 1e-6;",
        "nu [m^2/s] 1e-6;": get<scalar>("nu") returns the value
      - #include "file", #includeIfPresent, #includeEtc (relative to the including file),
        #remove key / #remove (k1 k2) / #remove "regex.*",
        #inputMode merge|overwrite|protect|warn|error|default, #default key value; ...
      - $macro substitution with scoping: $a, $a.b (sub-dictionary), $..x (parent scope),
        $:a.b (from the top), ${a.b}, and whole-dictionary macros (copy a dictionary)
      - dictionary merges: a dictionary entry defined twice is merged, a primitive entry
        defined twice is overwritten (OpenFOAM's default inputMode)
      - line (//) and block comments, quoted strings with escapes, verbatim #{ ... #}
      - quoted keywords ("(U|p).*") are regular expressions, tried after the
        literal keywords
      - switches: on/off/yes/no/true/false/y/n/none
    Macros and includes are expanded when reading, so a dictionary in memory holds the
    same entries `foamDictionary -expand` prints.

    Every entry remembers its file and line; lookups that fail throw sph::FatalError in
    OpenFOAM's IO-error layout naming file, line, entry and, for a keyword, the choices.
    Typed reads are checked: a scalar, float or vector component must be a finite number
    that fits the type (1e999, nan and inf are errors at their entry), an int or label an
    integer that fits (3.5, 1e30 and 99999999999999999999 are errors at their entry).
    Nesting, #include depth and macro recursion are bounded (see dictionaryParser.H).

Usage
    auto dict = sph::dictionary::read("case/system/controlDict");
    scalar endTime = dict.get<scalar>("endTime");
    word kernel = dict.getWord("kernel", {"quintic", "wendlandC2", "wendlandC4", "cubic"}, "quintic");
    const dictionary& fo = dict.subDict("functions");
    dict.checkKeys({"application", "startFrom", ...});   // unknown keyword -> fatal, lists valid
\*---------------------------------------------------------------------------*/
#pragma once

#include "error.H"
#include "primitives.H"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace sph
{

using word = std::string;

//- One lexical token of a primitive entry
struct token
{
    enum class Type { word, string, number, punctuation, verbatim };
    Type type = Type::word;
    std::string text;          // word / string contents / punctuation char / number as written
                               // / verbatim contents (between #{ and #})
    scalar number = 0;         // value if type == number
    bool isInteger = false;    // number written without '.', 'e'
    int line = 0;
};

class dictionary;

//- An entry: either a sub-dictionary or a primitive entry (a token stream)
class entry
{
public:
    const word& keyword() const { return keyword_; }
    bool isDict() const { return dict_ != nullptr; }
    const dictionary& dict() const { return *dict_; }
    dictionary& dict() { return *dict_; }
    const std::vector<token>& tokens() const { return tokens_; }
    const SourceLocation& location() const { return where_; }
    //- A quoted keyword, e.g. "(U|p).*": a regular expression (POSIX extended,
    //  matching the whole key) that lookups try after the literal keywords
    bool isPattern() const { return isPattern_; }

    // implementation detail, public for the parser
    word keyword_;
    std::vector<token> tokens_;
    std::unique_ptr<dictionary> dict_;
    SourceLocation where_;
    bool isPattern_ = false;
};

class dictionary
{
public:
    dictionary();
    ~dictionary();
    dictionary(const dictionary&);
    dictionary& operator=(const dictionary&);
    dictionary(dictionary&&) noexcept;
    dictionary& operator=(dictionary&&) noexcept;

    //- Read and expand a file. Throws FatalError (IO) with file/line on any error,
    //  including a missing file or a missing #include.
    static dictionary read(const std::filesystem::path& file);

    //- Parse text as if it were the file 'fileName' (includes relative to its folder)
    static dictionary parse(const std::string& text, const std::string& fileName);

    //- Scoped name, e.g. "case/system/controlDict/functions/probes" (file plus path)
    const std::string& name() const { return name_; }
    const SourceLocation& location() const { return where_; }
    const dictionary* parent() const { return parent_; }
    //- Dotted path from the top-level dictionary, e.g. "functions.probes"
    //  ("" for the top level), as used in error messages ("file: <file>.<scope>")
    const std::string& scope() const { return scope_; }
    //- scope() plus ".key": the name of an entry of this dictionary in messages
    std::string scopedKey(const word& key) const;

    bool found(const word& key) const;
    bool isDict(const word& key) const;
    std::vector<word> toc() const;              // keys in order of definition

    //- Entry by keyword: literal keywords first, then pattern keywords
    //  (last defined first), as OpenFOAM's default lookup. Not recursive.
    const entry* findEntry(const word& key) const;
    //- Scoped lookup as OpenFOAM's $macro / foamDictionary -entry:
    //  "a.b" (b in sub-dict a), "..x" (x one level up; each extra '.' one more),
    //  ":a.b" (from the top), "a/b", "../x", "/a/b" (slash form). A plain key is
    //  searched in this dictionary and then in the enclosing ones if 'recursive';
    //  a scoped key is not searched upwards (as OpenFOAM). A key containing dots
    //  that is not a scope ("alpha.water") is found as a keyword.
    //  Pattern keywords are tried if 'patternMatch' (OpenFOAM: yes for "$U;" in a
    //  dictionary, no for a macro inside a primitive entry).
    //  nullptr if not found; FatalError (IO) if ".." goes above the top level.
    const entry* findScoped(const word& scopedKey, bool recursive = true,
                            bool patternMatch = true) const;
    const entry& lookupEntry(const word& key) const;   // fatal if missing
    const dictionary* findDict(const word& key) const;
    const dictionary& subDict(const word& key) const;  // fatal if missing or not a dict
    dictionary& subDictOrAdd(const word& key);

    //- Location of an entry (or of this dictionary if key missing)
    SourceLocation location(const word& key) const;

    //- Typed lookup. T: scalar, float, int, label, bool, word (std::string), Vec3,
    //  std::vector<scalar|label|word|Vec3>. Fatal if missing or not convertible
    //  ("wrong token type - expected scalar, found word 'abc'"), or if the entry has
    //  tokens left over.
    template<class T> T get(const word& key) const;
    template<class T> T getOrDefault(const word& key, const T& deflt) const;
    template<class T> bool readIfPresent(const word& key, T& value) const;

    //- A keyword entry with its valid choices: fatal lists the choices if not one of them
    word getWord(const word& key, const std::vector<word>& choices) const;
    word getWord(const word& key, const std::vector<word>& choices, const word& deflt) const;

    //- Fatal (IO) error at the first entry whose keyword is not in 'allowed',
    //  listing the allowed ones. "FoamFile" is always allowed.
    void checkKeys(const std::vector<word>& allowed) const;

    //- Add or replace a primitive entry from text (programmatic defaults, -set options)
    void set(const word& key, const std::string& valueText);
    //- Add or replace a sub-dictionary
    dictionary& setDict(const word& key, const dictionary& d = dictionary());
    bool remove(const word& key);

    //- Write in OpenFOAM's layout (keyword value; nested dicts with braces),
    //  expanded, without the FoamFile header unless withHeader
    std::string toString(bool withHeader = false) const;

    //- Same keywords (and pattern flags) in the same order, same token streams
    //  (type and text) and equal sub-dictionaries; names and locations ignored
    bool operator==(const dictionary& other) const;
    bool operator!=(const dictionary& other) const { return !(*this == other); }

    // implementation detail, public for the parser
    //  reparent(): point the sub-dictionaries at this one and recompute their
    //  name() and scope() from this dictionary's (call after structural changes)
    std::string name_;
    std::string scope_;
    SourceLocation where_;
    const dictionary* parent_ = nullptr;
    std::vector<std::unique_ptr<entry>> entries_;
    void reparent();
    //  findLiteral(): the slot of the entry whose keyword is 'key' (pattern or
    //  not), or nullptr; constant time through an index kept beside entries_
    //  (appending needs nothing; call entriesChanged() after erasing, reordering
    //  or replacing an entry by one of another keyword or pattern flag)
    std::unique_ptr<entry>* findLiteral(const word& key);
    const entry* findLiteral(const word& key) const;
    void entriesChanged() const;

private:
    //- Bring the index up to date with the entries appended since
    void updateIndex() const;

    mutable std::unordered_map<word, std::size_t> index_;   // keyword -> position
    mutable std::vector<std::size_t> patternPositions_;     // of pattern keywords, ascending
    mutable std::size_t indexed_ = 0;                       // entries_[0, indexed_) indexed
};

//- One entry in OpenFOAM's layout at 'indentLevel' (4 spaces per level):
//  "keyword         value;\n" or "keyword\n{\n    ...\n}\n"
std::string toString(const entry& e, int indentLevel = 0);

//- The value of an entry: its tokens on one line ("( 0 -9.81 0 )") or,
//  for a dictionary, the braces block "{\n    ...\n}\n"
std::string valueString(const entry& e);

//- The case directory of a dictionary file, the value of $FOAM_CASE (and <case>)
//  for its #include lines: the parent of the file's directory if that is
//  "system", "constant" or a time directory (name starting with a digit, e.g. "0",
//  "0.orig"), or the grandparent if the parent is one of those
//  (constant/polyMesh/points); otherwise $FOAM_CASE if set, else ".".
//  ("case/system/controlDict" -> "case")
std::filesystem::path caseDirectory(const std::filesystem::path& file);

//- Read a switch word (on/off/yes/no/true/false/y/n/none) or throw std::invalid_argument
bool readSwitch(const std::string& w);

//- Conversion of a token stream, shared by get<T>; throws FatalError naming the entry.
//  Numeric types skip a leading dimension set ("[0 2 -1 0 0 0 0]", "[m^2/s]"),
//  optionally preceded by a name ("nu [..] 1e-6"). Lists may be written "(a b)",
//  "2(a b)", "2{a}" (uniform), each optionally preceded by a "List<T>" word.
//  Explicitly instantiated for the types listed at dictionary::get.
template<class T> T convertTokens(const entry& e, const dictionary& owner);

template<class T>
T dictionary::get(const word& key) const
{
    return convertTokens<T>(lookupEntry(key), *this);
}

template<class T>
T dictionary::getOrDefault(const word& key, const T& deflt) const
{
    const entry* e = findEntry(key);
    return e ? convertTokens<T>(*e, *this) : deflt;
}

template<class T>
bool dictionary::readIfPresent(const word& key, T& value) const
{
    const entry* e = findEntry(key);
    if (e) value = convertTokens<T>(*e, *this);
    return e != nullptr;
}

} // namespace sph
