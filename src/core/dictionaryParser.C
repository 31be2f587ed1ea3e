/*---------------------------------------------------------------------------*\
  sph4foam: reading dictionary text into a dictionary (see dictionaryParser.H).
\*---------------------------------------------------------------------------*/
#include "dictionaryParser.H"
#include "dictionaryTokeniser.H"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <regex>
#include <sstream>

namespace sph
{

namespace fs = std::filesystem;

bool readTextFile(const fs::path& file, std::string& text)
{
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) return false;
    std::ifstream in(file, std::ios::binary);
    if (!in) return false;
    std::ostringstream contents;
    contents << in.rdbuf();
    text = contents.str();
    return true;
}


std::string unreadableReason(const fs::path& file)
{
    std::error_code ec;
    if (fs::is_symlink(fs::symlink_status(file, ec)) && !fs::exists(file, ec))
    {
        return ": it is a broken symbolic link (its target does not exist)";
    }
    const fs::file_status status = fs::status(file, ec);
    if (!fs::exists(status)) return "";
    if (fs::is_directory(status)) return ": it is a directory, not a file";
    if (!fs::is_regular_file(status)) return ": it is not a regular file";
    return ": it cannot be read (check its permissions)";
}


bool patternMatches(const std::string& pattern, const std::string& key)
{
    try
    {
        return std::regex_match(key, std::regex(pattern, std::regex::extended));
    }
    catch (const std::regex_error&)
    {
        return false;
    }
}


namespace
{

enum class InputMode { merge, overwrite, protect, warn, error };

// Bounds on nesting: every nesting level is a level of recursion (reading,
// copying, writing, destroying), so deeper input would overflow the stack
constexpr int maxIncludeDepth = 64;
constexpr int maxNestingDepth = 128;   // { } of dictionaries, ( ) { } in an entry, ${ ${ } }

//- State shared by a file and everything it includes
struct ReadContext
{
    fs::path caseDir;
    InputMode mode = InputMode::merge;
    std::vector<std::string> includeStack;   // the files being read, outermost first
    std::vector<fs::path> includeIds;        // the same, canonical (to find a cycle)
    int dictDepth = 0;                       // of the dictionary being read (top: 0)
};

//- A file's identity for finding #include cycles: its canonical path
fs::path fileId(const fs::path& file)
{
    std::error_code ec;
    const fs::path id = fs::weakly_canonical(file, ec);
    return ec ? file.lexically_normal() : id;
}

//- Levels of sub-dictionaries below 'd' (0: none)
int nestingDepth(const dictionary& d)
{
    int depth = 0;
    for (const auto& e : d.entries_)
    {
        if (e->isDict()) depth = std::max(depth, 1 + nestingDepth(e->dict()));
    }
    return depth;
}

std::string tooDeep(const std::string& what)
{
    return what + " nested more than " + std::to_string(maxNestingDepth)
        + " levels deep (the reader's limit)";
}


// * * * * * * * * * * * * Adding entries (input modes)  * * * * * * * * * * //

//- Put 'e' in the slot 'existing' of 'd' (same keyword), keeping d's index right
void replaceEntry(dictionary& d, std::unique_ptr<entry>& existing, std::unique_ptr<entry> e)
{
    if (existing->isPattern_ != e->isPattern_) d.entriesChanged();
    existing = std::move(e);
    adoptEntry(d, *existing);
}


//- Merge 'src' into 'dst': sub-dictionaries recursively, anything else
//  replaced in place or appended (OpenFOAM's dictionary::merge)
void mergeDict(dictionary& dst, dictionary&& src)
{
    for (auto& e : src.entries_)
    {
        std::unique_ptr<entry>* existing = dst.findLiteral(e->keyword_);
        if (!existing)
        {
            dst.entries_.push_back(std::move(e));
            adoptEntry(dst, *dst.entries_.back());
        }
        else if ((*existing)->isDict() && e->isDict())
        {
            mergeDict((*existing)->dict(), std::move(e->dict()));
        }
        else
        {
            replaceEntry(dst, *existing, std::move(e));
        }
    }
    src.entries_.clear();
    src.entriesChanged();
}


void warnDuplicate(const dictionary& d, const entry& e)
{
    warning(std::cerr,
            msg() << "Reading \"" << e.where_.file << "\" at line " << e.where_.line
                  << "\nDuplicate entry '" << e.keyword_ << "' in dictionary \""
                  << d.name() << "\" ignored (#inputMode warn)");
}


//- Add 'e' to 'd' as OpenFOAM does when reading with input mode 'mode'
void addEntry(dictionary& d, std::unique_ptr<entry> e, InputMode mode)
{
    std::unique_ptr<entry>* existing = d.findLiteral(e->keyword_);
    if (!existing)
    {
        d.entries_.push_back(std::move(e));
        adoptEntry(d, *d.entries_.back());
        return;
    }
    switch (mode)
    {
        case InputMode::protect:
            return;
        case InputMode::warn:
            warnDuplicate(d, *e);
            return;
        case InputMode::error:
            fatalIOError("duplicate entry: " + e->keyword_, e->where_, d.scopedKey(e->keyword_));
        case InputMode::merge:
            if ((*existing)->isDict() && e->isDict())
            {
                mergeDict((*existing)->dict(), std::move(e->dict()));
                return;
            }
            break;
        case InputMode::overwrite:
            break;
    }
    replaceEntry(d, *existing, std::move(e));
}


// * * * * * * * * * * * * * * * * Environment  * * * * * * * * * * * * * * //

bool isMacro(const token& t)
{
    return t.type == token::Type::word && t.text.size() > 1 && t.text[0] == '$';
}

bool isDirective(const token& t)
{
    return t.type == token::Type::word && t.text.size() > 1 && t.text[0] == '#';
}

bool isVariableChar(char c)
{
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == ':' || c == '_';
}

std::optional<std::string> environmentValue(const std::string& name, const ReadContext& ctx)
{
    if (name == "FOAM_CASE") return ctx.caseDir.string();
    if (const char* value = std::getenv(name.c_str())) return std::string(value);
    return std::nullopt;
}

fs::path etcDirectory()
{
    const char* project = std::getenv("WM_PROJECT_DIR");
    return project ? fs::path(project) / "etc" : fs::path();
}

//- The text a primitive entry stands for inside a string: its tokens
//  separated by spaces, strings without their quotes
std::string plainText(const std::vector<token>& tokens)
{
    std::string out;
    for (const token& t : tokens)
    {
        if (!out.empty()) out += ' ';
        out += (t.type == token::Type::string) ? t.text : writeToken(t);
    }
    return out;
}


// * * * * * * * * * * * * * * * * * Parser * * * * * * * * * * * * * * * * //

//- Reads the tokens of one file into a dictionary
class Parser
{
public:
    Parser(ReadContext& ctx, const std::string& text, const std::string& file, bool isInclude)
    :
        ctx_(ctx),
        file_(file),
        dir_(fs::path(file).parent_path()),
        tokens_(tokenise(text, file)),
        isInclude_(isInclude)
    {}

    void readInto(dictionary& d) { readBody(d, nullptr); }

private:
    ReadContext& ctx_;
    std::string file_;
    fs::path dir_;
    std::vector<token> tokens_;
    std::size_t pos_ = 0;
    bool isInclude_;
    int depth_ = 0;

    bool atEnd() const { return pos_ >= tokens_.size(); }
    const token& peek() const { return tokens_[pos_]; }
    const token& take() { return tokens_[pos_++]; }
    int lastLine() const { return tokens_.empty() ? 1 : tokens_.back().line; }

    //- Fatal IO error at 'line' of this file, naming 'key' of 'd' (or 'd')
    [[noreturn]] void error(const std::string& message, int line,
                            const dictionary& d, const word& key = "") const
    {
        fatalIOError(message, SourceLocation{file_, line},
                     key.empty() ? d.scope() : d.scopedKey(key));
    }

    // * * * * * * * * * * * * * * Statements  * * * * * * * * * * * * * * //

    //- Statements up to the '}' matching 'open' (or to the end if nullptr)
    void readBody(dictionary& d, const token* open)
    {
        while (!atEnd())
        {
            const token& t = take();
            if (isPunct(t, '}'))
            {
                if (open) return;
                error("Unexpected '}' while reading dictionary", t.line, d);
            }
            if (!isPunct(t, ';'))
            {
                readStatement(d, t);
            }
        }
        if (open)
        {
            error("Unexpected EOF while reading dictionary entry '" + d.scope()
                  + "': the '{' opened at line " + std::to_string(open->line)
                  + " is not closed", open->line, d);
        }
    }

    void readStatement(dictionary& d, const token& t)
    {
        if (isDirective(t))
        {
            directive(d, t);
        }
        else if (isMacro(t))
        {
            mergeMacroDict(d, t);
        }
        else
        {
            readKeywordEntry(d, t, ctx_.mode);
        }
    }

    void checkKeyword(const dictionary& d, const token& key) const
    {
        if (key.type == token::Type::string)
        {
            try
            {
                std::regex check(key.text, std::regex::extended);
            }
            catch (const std::regex_error&)
            {
                error("Invalid regular expression in keyword " + quoteString(key.text),
                      key.line, d);
            }
        }
        else if (key.type != token::Type::word || isMacro(key) || isDirective(key))
        {
            error("Expected a keyword (a word or a quoted string), found "
                  + describeToken(key), key.line, d);
        }
    }

    std::unique_ptr<entry> newEntry(const token& key) const
    {
        auto e = std::make_unique<entry>();
        e->keyword_ = key.text;
        e->isPattern_ = (key.type == token::Type::string);
        e->where_ = SourceLocation{file_, key.line};
        return e;
    }

    void readKeywordEntry(dictionary& d, const token& key, InputMode mode)
    {
        checkKeyword(d, key);
        std::unique_ptr<entry> e =
            (!atEnd() && isPunct(peek(), '{'))
          ? readSubDict(d, key, take())
          : readPrimitive(d, key);

        const bool includedHeader =
            isInclude_ && depth_ == 0 && e->keyword_ == "FoamFile" && e->isDict();
        if (!includedHeader)
        {
            addEntry(d, std::move(e), mode);
        }
    }

    std::unique_ptr<entry> readSubDict(const dictionary& d, const token& key, const token& brace)
    {
        std::unique_ptr<entry> e = newEntry(key);
        e->dict_ = std::make_unique<dictionary>();
        dictionary& sub = *e->dict_;
        sub.parent_ = &d;
        sub.name_ = d.name() + "/" + key.text;
        sub.scope_ = d.scopedKey(key.text);
        sub.where_ = e->where_;

        if (ctx_.dictDepth >= maxNestingDepth)
        {
            error(tooDeep("Dictionary '" + key.text + "' (opened at line "
                          + std::to_string(brace.line) + ")"), brace.line, d, key.text);
        }
        ++depth_;
        ++ctx_.dictDepth;
        readBody(sub, &brace);
        --ctx_.dictDepth;
        --depth_;
        return e;
    }

    std::unique_ptr<entry> readPrimitive(const dictionary& d, const token& key)
    {
        const std::vector<token> raw = collectStatement(d, key);
        std::unique_ptr<entry> e = newEntry(key);

        if (raw.size() == 1 && isMacro(raw[0]))
        {
            const entry* source = lookupMacro(d, raw[0]);
            if (source && source->isDict())
            {
                checkCopyDepth(d, key, raw[0], source->dict(), 1);
                e->dict_ = std::make_unique<dictionary>(source->dict());
                e->dict_->where_ = e->where_;
                return e;
            }
        }
        e->tokens_ = expandMacros(d, raw);
        checkNumbers(d, key, e->tokens_);
        return e;
    }

    //- A dictionary copied by a macro must not nest deeper than the limit
    void checkCopyDepth(const dictionary& d, const token& key, const token& macro,
                        const dictionary& source, int levels) const
    {
        if (ctx_.dictDepth + levels + nestingDepth(source) > maxNestingDepth)
        {
            error(tooDeep("Dictionary copied by " + macro.text + " into '" + key.text + "'"),
                  macro.line, d, key.text);
        }
    }

    //- A number that does not fit a double (1e999) is read as inf by strtod:
    //  an error at the entry, as no entry of a case can mean an infinite value
    void checkNumbers(const dictionary& d, const token& key, const std::vector<token>& tokens) const
    {
        for (const token& t : tokens)
        {
            if (t.type == token::Type::number && !std::isfinite(t.number))
            {
                error("Number " + t.text + " in entry '" + key.text + "' at line "
                      + std::to_string(t.line) + " is out of range: it does not fit a double"
                      " (largest magnitude about 1.8e308)", t.line, d, key.text);
            }
        }
    }

    //- Tokens up to the ';' outside ( ) and { }
    std::vector<token> collectStatement(const dictionary& d, const token& key)
    {
        const std::string what = "entry '" + key.text + "' (starting at line "
            + std::to_string(key.line) + ")";
        std::vector<token> out;
        std::vector<const token*> open;
        while (!atEnd())
        {
            const token& t = take();
            if (open.empty() && isPunct(t, ';')) return out;

            if (isPunct(t, '(') || isPunct(t, '{'))
            {
                if (open.size() >= std::size_t(maxNestingDepth))
                {
                    error(tooDeep("Brackets in " + what), t.line, d, key.text);
                }
                open.push_back(&t);
            }
            else if (isPunct(t, ')') || isPunct(t, '}'))
            {
                if (open.empty())
                {
                    error("Unexpected '" + t.text + "' at line " + std::to_string(t.line)
                          + " while reading " + what + " - missing ';'?",
                          key.line, d, key.text);
                }
                const char opener = (t.text[0] == ')') ? '(' : '{';
                if (!isPunct(*open.back(), opener))
                {
                    error("Imbalanced brackets in " + what + ": '" + t.text + "' at line "
                          + std::to_string(t.line) + " closes the '" + open.back()->text
                          + "' of line " + std::to_string(open.back()->line),
                          t.line, d, key.text);
                }
                open.pop_back();
            }
            out.push_back(t);
        }
        std::string detail = open.empty() ? " - missing ';'?"
            : ": the '" + open.back()->text + "' of line "
              + std::to_string(open.back()->line) + " is not closed";
        error("ill defined primitiveEntry starting at keyword '" + key.text + "' on line "
              + std::to_string(key.line) + " and ending at line "
              + std::to_string(lastLine()) + detail, key.line, d, key.text);
    }

    // * * * * * * * * * * * * * * * Macros  * * * * * * * * * * * * * * * //

    //- The name a macro token refers to: "$a.b" -> "a.b", "${..x}" -> "..x",
    //  with macros nested inside ${...} expanded first
    std::string macroName(const dictionary& d, const token& t) const
    {
        if (t.text.size() > 2 && t.text[1] == '{')
        {
            return expandString(d, t.text.substr(2, t.text.size() - 3), t.line);
        }
        return t.text.substr(1);
    }

    //- The entry a macro names, or nullptr. Pattern keywords match only for
    //  "$name;" in a dictionary (OpenFOAM: "(U|k)Final" { $U; ... }).
    const entry* lookupMacro(const dictionary& d, const token& t, bool patterns = false) const
    {
        const std::string name = macroName(d, t);
        try
        {
            return d.findScoped(name, true, patterns);
        }
        catch (const FatalError& err)
        {
            error(err.message(), t.line, d);
        }
    }

    std::vector<token> expandMacros(const dictionary& d, const std::vector<token>& raw) const
    {
        std::vector<token> out;
        for (const token& t : raw)
        {
            if (!isMacro(t))
            {
                out.push_back(t);
                continue;
            }
            for (token expanded : macroTokens(d, t))
            {
                expanded.line = t.line;
                out.push_back(std::move(expanded));
            }
        }
        return out;
    }

    [[noreturn]] void undefinedMacro(const dictionary& d, const token& t,
                                     const std::string& name) const
    {
        error("Illegal dictionary entry or environment variable name \"" + name
              + "\" (undefined macro " + t.text + ")", t.line, d);
    }

    std::vector<token> macroTokens(const dictionary& d, const token& t) const
    {
        if (const entry* source = lookupMacro(d, t))
        {
            return source->isDict()
                ? tokenise(valueString(*source), file_, t.line)
                : source->tokens_;
        }
        const std::string name = macroName(d, t);
        if (std::optional<std::string> value = environmentValue(name, ctx_))
        {
            return tokenise(*value, file_, t.line);
        }
        undefinedMacro(d, t, name);
    }

    //- "$a" -> the value as text, for ${...} names and file names
    std::string variableText(const dictionary& d, const std::string& name, int line) const
    {
        const token t = wordToken("$" + name, line);
        if (const entry* source = lookupMacro(d, t))
        {
            if (source->isDict())
            {
                error("Cannot use dictionary '" + name + "' inside a name or string",
                      line, d);
            }
            return plainText(source->tokens_);
        }
        if (std::optional<std::string> value = environmentValue(name, ctx_)) return *value;
        undefinedMacro(d, t, name);
    }

    //- Expand $name and ${name} in a string (names: letters, digits . : _)
    std::string expandString(const dictionary& d, const std::string& s, int line,
                             int depth = 0) const
    {
        if (depth > maxNestingDepth)
        {
            error(tooDeep("Macros ${...} in \"" + s.substr(0, 40) + "...\""), line, d);
        }
        std::string out;
        std::size_t i = 0;
        while (i < s.size())
        {
            if (s[i] != '$')
            {
                out += s[i++];
                continue;
            }
            std::string name;
            if (i + 1 < s.size() && s[i + 1] == '{')
            {
                const std::size_t close = matchingBrace(s, i + 1);
                if (close == std::string::npos)
                {
                    error("Missing '}' in \"" + s + "\"", line, d);
                }
                name = expandString(d, s.substr(i + 2, close - i - 2), line, depth + 1);
                i = close + 1;
            }
            else
            {
                std::size_t end = i + 1;
                while (end < s.size() && isVariableChar(s[end])) ++end;
                name = s.substr(i + 1, end - i - 1);
                i = end;
            }
            if (name.empty())
            {
                out += '$';
                continue;
            }
            out += variableText(d, name, line);
        }
        return out;
    }

    static std::size_t matchingBrace(const std::string& s, std::size_t open)
    {
        int depth = 0;
        for (std::size_t i = open; i < s.size(); ++i)
        {
            if (s[i] == '{') ++depth;
            if (s[i] == '}' && --depth == 0) return i;
        }
        return std::string::npos;
    }

    //- "$bar;" in a dictionary: bar's entries are read here
    void mergeMacroDict(dictionary& d, const token& t)
    {
        const entry* source = lookupMacro(d, t, true);
        if (!source)
        {
            error("Attempt to use undefined variable " + t.text + " (no dictionary '"
                  + macroName(d, t) + "' in scope)", t.line, d);
        }
        if (!source->isDict())
        {
            error("Attempt to use primitive entry '" + macroName(d, t)
                  + "' as a sub-dictionary (" + t.text + ")", t.line, d);
        }
        checkCopyDepth(d, t, t, source->dict(), 0);
        dictionary copy(source->dict());
        for (auto& e : copy.entries_)
        {
            addEntry(d, std::move(e), ctx_.mode);
        }
    }

    // * * * * * * * * * * * * * * Directives  * * * * * * * * * * * * * * //

    void directive(dictionary& d, const token& t)
    {
        const std::string& name = t.text;
        if (name == "#include") include(d, t, false);
        else if (name == "#includeIfPresent" || name == "#sinclude") include(d, t, true);
        else if (name == "#includeEtc") includeEtc(d, t, false);
        else if (name == "#includeEtcIfPresent" || name == "#sincludeEtc") includeEtc(d, t, true);
        else if (name == "#remove") removeEntries(d, t);
        else if (name == "#inputMode") ctx_.mode = readInputMode(d, t);
        else if (name == "#default") oneEntry(d, t, InputMode::protect);
        else if (name == "#merge") oneEntry(d, t, InputMode::merge);
        else if (name == "#overwrite") oneEntry(d, t, InputMode::overwrite);
        else if (name == "#warn") oneEntry(d, t, InputMode::warn);
        else if (name == "#error") oneEntry(d, t, InputMode::error);
        else error("Unknown or unsupported directive '" + name + "'", t.line, d);
    }

    //- The word or string that follows a directive
    const token& argument(const dictionary& d, const token& t, const std::string& what)
    {
        if (atEnd() || (peek().type != token::Type::string && peek().type != token::Type::word))
        {
            error("Expected " + what + " after " + t.text
                  + (atEnd() ? ", found end of file" : ", found " + describeToken(peek())),
                  t.line, d);
        }
        return take();
    }

    //- A file name with $VAR, ${VAR}, ~, <case>, <system>, <constant>, <etc> expanded
    std::string expandFileName(const dictionary& d, const std::string& name, int line) const
    {
        const std::pair<const char*, fs::path> tags[] = {
            {"<case>", ctx_.caseDir},
            {"<system>", ctx_.caseDir / "system"},
            {"<constant>", ctx_.caseDir / "constant"},
            {"<etc>", etcDirectory()},
        };
        for (const auto& [tag, dir] : tags)
        {
            const std::string t(tag);
            if (name.compare(0, t.size(), t) == 0)
            {
                return dir.string() + expandString(d, name.substr(t.size()), line);
            }
        }
        if (name.size() > 0 && name[0] == '~' && (name.size() == 1 || name[1] == '/'))
        {
            const char* home = std::getenv("HOME");
            return std::string(home ? home : "") + expandString(d, name.substr(1), line);
        }
        return expandString(d, name, line);
    }

    void include(dictionary& d, const token& t, bool optional)
    {
        const token& arg = argument(d, t, "a file name");
        fs::path file = expandFileName(d, arg.text, arg.line);
        if (file.is_relative()) file = dir_ / file;
        file = file.lexically_normal();

        std::string text;
        if (!readTextFile(file, text))
        {
            if (optional) return;
            error("Cannot open include file \"" + file.string()
                  + "\" while reading dictionary \"" + d.name() + "\""
                  + unreadableReason(file), t.line, d);
        }
        readIncluded(d, text, file.string(), t.line);
    }

    void includeEtc(dictionary& d, const token& t, bool optional)
    {
        const token& arg = argument(d, t, "a file name");
        const fs::path name = expandFileName(d, arg.text, arg.line);
        const fs::path file = name.is_absolute() ? name : etcDirectory() / name;

        std::string text;
        if (!readTextFile(file, text))
        {
            if (optional) return;
            const char* project = std::getenv("WM_PROJECT_DIR");
            error("Cannot open etc file \"" + name.string() + "\" while reading dictionary \""
                  + d.name() + "\" (searched " + (project ? file.string()
                  : std::string("nothing: WM_PROJECT_DIR is not set")) + ")", t.line, d);
        }
        readIncluded(d, text, file.string(), t.line);
    }

    void readIncluded(dictionary& d, const std::string& text, const std::string& file, int line)
    {
        std::vector<std::string>& stack = ctx_.includeStack;
        const fs::path id = fileId(file);
        const bool recursive =
            std::find(ctx_.includeIds.begin(), ctx_.includeIds.end(), id) != ctx_.includeIds.end();
        if (recursive || stack.size() > std::size_t(maxIncludeDepth))
        {
            std::string chain;
            for (const std::string& f : stack) chain += "\"" + f + "\" -> ";
            error("#include nested more than " + std::to_string(maxIncludeDepth) + " levels deep"
                  + (recursive ? ": a file includes itself, which never ends (" : " (")
                  + chain + "\"" + file + "\")", line, d);
        }
        stack.push_back(file);
        ctx_.includeIds.push_back(id);
        Parser included(ctx_, text, file, true);
        included.readInto(d);
        ctx_.includeIds.pop_back();
        stack.pop_back();
    }

    //- "#remove key", "#remove "regex"", "#remove (k1 "k.*")"
    void removeEntries(dictionary& d, const token& t)
    {
        std::vector<token> keys;
        if (!atEnd() && isPunct(peek(), '('))
        {
            take();
            while (!atEnd() && !isPunct(peek(), ')')) keys.push_back(take());
            if (atEnd()) error("Missing ')' after " + t.text + " (", t.line, d);
            take();
        }
        else
        {
            keys.push_back(argument(d, t, "a keyword or a list of keywords"));
        }

        for (const token& key : keys)
        {
            if (key.type != token::Type::word && key.type != token::Type::string)
            {
                error("Expected a keyword in " + t.text + ", found " + describeToken(key),
                      key.line, d);
            }
            auto matches = [&key](const std::unique_ptr<entry>& e)
            {
                return e->keyword_ == key.text
                    || (key.type == token::Type::string && patternMatches(key.text, e->keyword_));
            };
            d.entries_.erase(std::remove_if(d.entries_.begin(), d.entries_.end(), matches),
                             d.entries_.end());
        }
        d.entriesChanged();
    }

    InputMode readInputMode(const dictionary& d, const token& t)
    {
        const token& arg = argument(d, t, "an input mode");
        static const std::vector<std::pair<std::string, InputMode>> modes = {
            {"merge", InputMode::merge}, {"default", InputMode::merge},
            {"overwrite", InputMode::overwrite}, {"protect", InputMode::protect},
            {"warn", InputMode::warn}, {"error", InputMode::error},
        };
        std::vector<std::string> names;
        for (const auto& [name, mode] : modes)
        {
            if (arg.text == name) return mode;
            names.push_back(name);
        }
        fatalIOError("Unknown #inputMode '" + arg.text + "'",
                     SourceLocation{file_, arg.line}, d.scope(), names);
    }

    //- "#default key value;" and friends: one entry read with 'mode'
    void oneEntry(dictionary& d, const token& t, InputMode mode)
    {
        if (atEnd()) error("Expected an entry after " + t.text, t.line, d);
        readKeywordEntry(d, take(), mode);
    }
};

} // namespace


void parseDictionaryText(dictionary& top,
                         const std::string& text,
                         const std::string& fileName,
                         const fs::path& caseDir)
{
    top.name_ = fileName;
    top.scope_.clear();
    top.where_ = SourceLocation{fileName, 1};
    top.parent_ = nullptr;

    ReadContext ctx;
    std::error_code ec;
    const fs::path absoluteCase = fs::absolute(caseDir, ec);
    ctx.caseDir = (ec ? caseDir : absoluteCase).lexically_normal();
    if (ctx.caseDir.filename().empty()) ctx.caseDir = ctx.caseDir.parent_path();   // "x/." -> "x"
    ctx.includeStack.push_back(fileName);
    ctx.includeIds.push_back(fileId(fileName));
    Parser(ctx, text, fileName, false).readInto(top);
    top.reparent();
}

} // namespace sph
