/*---------------------------------------------------------------------------*\
  sph4foam: the lexer of OpenFOAM dictionaries (see dictionaryTokeniser.H).
\*---------------------------------------------------------------------------*/
#include "dictionaryTokeniser.H"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>

namespace sph
{

namespace
{

bool isSpace(char c)
{
    return std::isspace(static_cast<unsigned char>(c)) != 0;
}

//- Characters that are a token by themselves (OpenFOAM's punctuation,
//  except '-', which may start a number)
bool isPunctuationChar(char c)
{
    switch (c)
    {
        case ';': case '(': case ')': case '[': case ']': case '{': case '}':
        case ':': case ',': case '=': case '+': case '*': case '/':
            return true;
        default:
            return false;
    }
}

//- OpenFOAM's word::valid(c)
bool isWordChar(char c)
{
    return !isSpace(c) && c != '"' && c != '\'' && c != '/' && c != ';'
        && c != '{' && c != '}';
}

bool isNumberStart(char c)
{
    return c == '-' || c == '.' || std::isdigit(static_cast<unsigned char>(c));
}

bool isNumberChar(char c)
{
    return std::isdigit(static_cast<unsigned char>(c))
        || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-';
}


//- Position of the first byte of 's' that is not part of valid UTF-8, or npos
std::size_t invalidUtf8(const std::string& s)
{
    std::size_t i = 0;
    while (i < s.size())
    {
        const unsigned char c = static_cast<unsigned char>(s[i]);
        const int extra = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xe ? 2
                        : (c >> 3) == 0x1e ? 3 : -1;
        if (extra < 0 || c == 0xc0 || c == 0xc1 || c > 0xf4) return i;
        if (i + extra >= s.size()) return i;
        for (int k = 1; k <= extra; ++k)
        {
            if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return i;
        }
        i += 1 + extra;
    }
    return std::string::npos;
}


//- Character source with line counting
class Lexer
{
public:
    Lexer(const std::string& text, const std::string& fileName, int firstLine)
    :
        text_(text), file_(fileName), line_(firstLine)
    {}

    std::vector<token> run()
    {
        checkNoNul();
        std::vector<token> tokens;
        while (skipSpaceAndComments())
        {
            tokens.push_back(next());
            checkUtf8(tokens.back());
        }
        return tokens;
    }

private:
    const std::string& text_;
    std::string file_;
    std::size_t pos_ = 0;
    int line_;

    bool atEnd() const { return pos_ >= text_.size(); }
    char peek(std::size_t ahead = 0) const
    {
        return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0';
    }
    char get()
    {
        const char c = text_[pos_++];
        if (c == '\n') ++line_;
        return c;
    }

    [[noreturn]] void error(const std::string& message, int line) const
    {
        fatalIOError(message, SourceLocation{file_, line}, "");
    }

    //- A NUL byte anywhere: a binary or truncated file, not a dictionary
    void checkNoNul() const
    {
        const std::size_t nul = text_.find('\0');
        if (nul == std::string::npos) return;
        const int line = line_ + int(std::count(text_.begin(), text_.begin() + nul, '\n'));
        error("NUL byte (0x00) at line " + std::to_string(line) + ", byte "
              + std::to_string(nul + 1) + ": the file is binary or corrupt, not a text "
              "dictionary (rewrite it as text)", line);
    }

    //- Words, strings and verbatim text must be UTF-8 (comments may hold anything)
    void checkUtf8(const token& t) const
    {
        const std::size_t bad = invalidUtf8(t.text);
        if (bad == std::string::npos) return;
        char byte[8];
        std::snprintf(byte, sizeof byte, "0x%02x", static_cast<unsigned char>(t.text[bad]));
        std::size_t shown = std::min<std::size_t>(bad, 40);
        while (shown > 0 && (static_cast<unsigned char>(t.text[shown]) >> 6) == 0x2) --shown;
        error(std::string("Invalid UTF-8 byte ") + byte + " in a token starting at line "
              + std::to_string(t.line) + " (after \"" + t.text.substr(0, shown)
              + "\"): save the file as UTF-8 text", t.line);
    }

    //- Skip white space and comments; false at the end of the text
    bool skipSpaceAndComments()
    {
        while (!atEnd())
        {
            if (isSpace(peek()))
            {
                get();
            }
            else if (peek() == '/' && peek(1) == '/')
            {
                while (!atEnd() && peek() != '\n') get();
            }
            else if (peek() == '/' && peek(1) == '*')
            {
                skipBlockComment();
            }
            else
            {
                return true;
            }
        }
        return false;
    }

    void skipBlockComment()
    {
        const int startLine = line_;
        get(); get();
        while (!atEnd())
        {
            if (peek() == '*' && peek(1) == '/')
            {
                get(); get();
                return;
            }
            get();
        }
        error("Unterminated comment: '/*' opened at line "
              + std::to_string(startLine) + " is not closed by '*/'", startLine);
    }

    token next()
    {
        const char c = peek();
        if (isPunctuationChar(c)) return punctuationToken(get(), line_);
        if (c == '"') return readString();
        if (c == '#' && peek(1) == '{') return readVerbatim();
        if (c == '#') return readPrefixedWord();
        if (c == '$' && peek(1) == '{') return readBracedVariable();
        if (c == '$') return readPrefixedWord();
        if (isNumberStart(c)) return readNumber();
        if (c == '\'') error("Invalid first character found : '", line_);
        return wordToken(readWordChars(), line_);
    }

    //- Word characters, keeping '(' ... ')' pairs inside the word
    std::string readWordChars()
    {
        std::string w;
        int depth = 0;
        while (!atEnd() && isWordChar(peek()))
        {
            if (peek() == '(')
            {
                ++depth;
            }
            else if (peek() == ')')
            {
                if (depth == 0) break;
                --depth;
            }
            w += get();
        }
        return w;
    }

    //- "#directive" or "$macro": the prefix and the word after it
    token readPrefixedWord()
    {
        const int line = line_;
        std::string w(1, get());
        w += readWordChars();
        if (w.size() == 1)
        {
            error(std::string("Missing name after '") + w + "'", line);
        }
        return wordToken(w, line);
    }

    //- "${...}" up to the matching '}'
    token readBracedVariable()
    {
        const int line = line_;
        std::string w;
        w += get();
        int depth = 0;
        while (!atEnd() && !isSpace(peek()) && peek() != ';' && peek() != '"')
        {
            const char c = get();
            w += c;
            if (c == '{') ++depth;
            if (c == '}' && --depth == 0) return wordToken(w, line);
        }
        error("Unterminated macro '" + w + "': missing '}'", line);
    }

    token readString()
    {
        const int line = line_;
        get();
        std::string s;
        bool escaped = false;
        while (!atEnd())
        {
            const char c = get();
            if (c == '"' || c == '\n')
            {
                if (!escaped && c == '"') return stringToken(s, line);
                if (!escaped)
                {
                    error("found '\\n' while reading string \""
                          + s.substr(0, 80) + "...\"", line);
                }
                s.pop_back();   // the escaping backslash
                escaped = false;
            }
            else if (c == '\\')
            {
                escaped = !escaped;
            }
            else
            {
                escaped = false;
            }
            s += c;
        }
        error("Unterminated string starting at line " + std::to_string(line), line);
    }

    token stringToken(const std::string& s, int line) const
    {
        token t;
        t.type = token::Type::string;
        t.text = s;
        t.line = line;
        return t;
    }

    token readVerbatim()
    {
        const int line = line_;
        get(); get();
        std::string s;
        while (!atEnd())
        {
            if (peek() == '#' && peek(1) == '}')
            {
                get(); get();
                token t;
                t.type = token::Type::verbatim;
                t.text = s;
                t.line = line;
                return t;
            }
            s += get();
        }
        error("Unterminated verbatim string: '#{' opened at line "
              + std::to_string(line) + " is not closed by '#}'", line);
    }

    token readNumber()
    {
        const int line = line_;
        std::string s;
        while (!atEnd() && isNumberChar(peek())) s += get();

        if (s == "-") return punctuationToken('-', line);

        token t;
        t.type = token::Type::number;
        t.text = s;
        t.line = line;
        if (parseInteger(s, t) || parseScalar(s, t)) return t;
        error("Bad number '" + s + "'", line);
    }

    static bool parseInteger(const std::string& s, token& t)
    {
        const std::size_t start = (s[0] == '-') ? 1 : 0;
        if (start == s.size()) return false;
        for (std::size_t i = start; i < s.size(); ++i)
        {
            if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
        }
        errno = 0;
        char* end = nullptr;
        const long long value = std::strtoll(s.c_str(), &end, 10);
        if (errno == ERANGE) return false;
        t.isInteger = true;
        t.number = static_cast<scalar>(value);
        return true;
    }

    static bool parseScalar(const std::string& s, token& t)
    {
        char* end = nullptr;
        const double value = std::strtod(s.c_str(), &end);
        if (end != s.c_str() + s.size()) return false;
        t.isInteger = false;
        t.number = value;
        return true;
    }
};

} // namespace


std::vector<token> tokenise(const std::string& text, const std::string& fileName, int firstLine)
{
    return Lexer(text, fileName, firstLine).run();
}


token punctuationToken(char c, int line)
{
    token t;
    t.type = token::Type::punctuation;
    t.text = std::string(1, c);
    t.line = line;
    return t;
}


token wordToken(const std::string& w, int line)
{
    token t;
    t.type = token::Type::word;
    t.text = w;
    t.line = line;
    return t;
}


bool isPunct(const token& t, char c)
{
    return t.type == token::Type::punctuation && t.text.size() == 1 && t.text[0] == c;
}


std::string quoteString(const std::string& s)
{
    // As OpenFOAM writes strings: a backslash is written before a quote and
    // before a newline; pending backslashes are written with the character
    // that follows them; trailing backslashes are dropped.
    std::string out = "\"";
    int backslashes = 0;
    for (const char c : s)
    {
        if (c == '\\')
        {
            ++backslashes;
            continue;
        }
        if (c == '\n' || c == '"') ++backslashes;
        out.append(backslashes, '\\');
        backslashes = 0;
        out += c;
    }
    return out + "\"";
}


std::string writeToken(const token& t)
{
    switch (t.type)
    {
        case token::Type::string: return quoteString(t.text);
        case token::Type::verbatim: return "#{" + t.text + "#}";
        default: return t.text;
    }
}


std::string writeTokens(const std::vector<token>& tokens)
{
    std::string out;
    for (const token& t : tokens)
    {
        if (!out.empty()) out += ' ';
        out += writeToken(t);
    }
    return out;
}


std::string describeToken(const token& t)
{
    switch (t.type)
    {
        case token::Type::word: return "word '" + t.text + "'";
        case token::Type::string: return "string " + quoteString(t.text);
        case token::Type::number: return (t.isInteger ? "label " : "scalar ") + t.text;
        case token::Type::punctuation: return "punctuation '" + t.text + "'";
        case token::Type::verbatim: return "verbatim string #{" + t.text.substr(0, 40) + "#}";
    }
    return "token '" + t.text + "'";
}

} // namespace sph
