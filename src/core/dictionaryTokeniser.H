/*---------------------------------------------------------------------------*\
  sph4foam: the lexer of OpenFOAM dictionaries (private to sphCore).

Description
    Splits dictionary text into tokens following the rules of OpenFOAM's
    ISstream::read(token&), so that text is cut where OpenFOAM cuts it:
      - punctuation:  ; ( ) [ ] { } : , = + * /    ('-' only when alone)
      - numbers:      start with '-', '.' or a digit and consist of digits,
                      '.', 'e', 'E', '+', '-'; "-" alone is punctuation;
                      anything else made of those characters is an error
      - strings:      "..." where \" is a quote, backslash-newline continues
                      the line, every other backslash is kept; a bare newline
                      is an error
      - verbatim:     #{ ... #}   (token text is the contents)
      - words:        any other run of characters except white space, quotes,
                      / ; { } ; '(' ... ')' pairs are part of the word, so
                      "div(phi,U)" is one word, and so is "s]" in "[m^2/s]"
      - "$name", "${...}" (macros) and "#name" (directives) are words
    Line and block comments are skipped. Every token records its line.
    A NUL byte anywhere, or a word, string or verbatim text that is not valid
    UTF-8, is an error naming the line (comments may hold any other bytes).
\*---------------------------------------------------------------------------*/
#pragma once

#include "dictionary.H"

#include <string>
#include <vector>

namespace sph
{

//- Tokenise 'text' read from 'fileName' (used in error messages), with the
//  first character at line 'firstLine'. Throws FatalError (IO) on bad input.
std::vector<token> tokenise(const std::string& text,
                            const std::string& fileName,
                            int firstLine = 1);

//- A punctuation token
token punctuationToken(char c, int line = 0);

//- A word token
token wordToken(const std::string& w, int line = 0);

//- Is the token the punctuation character c?
bool isPunct(const token& t, char c);

//- The token as it is written in a dictionary (strings quoted and escaped)
std::string writeToken(const token& t);

//- A string's contents written in quotes, escaped as OpenFOAM does
std::string quoteString(const std::string& s);

//- Tokens written on one line, separated by single spaces
std::string writeTokens(const std::vector<token>& tokens);

//- For messages: "word 'abc'", "label 3", "scalar 2.5", "string \"x\"", ...
std::string describeToken(const token& t);

} // namespace sph
