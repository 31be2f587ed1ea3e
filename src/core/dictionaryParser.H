/*---------------------------------------------------------------------------*\
  sph4foam: reading dictionary text into a dictionary (private to sphCore).

Description
    The grammar and the directives of OpenFOAM dictionaries, expanded while
    reading as OpenFOAM (v1912) does:

      body      := { statement }
      statement := keyword '{' body '}'          sub-dictionary
                 | keyword tokens ';'            primitive entry (tokens may hold
                                                 balanced ( ) and { } with ';')
                 | '$' name [';']                merge a dictionary's entries here
                 | '#' directive ...
                 | ';'                           ignored
      keyword   := word | "quoted string"        (quoted: a regular expression)

    Directives: #include / #includeIfPresent / #sinclude / #includeEtc "file",
    #remove key | #remove (k1 "k.*"), #inputMode merge|overwrite|protect|warn|
    error|default, and the one-entry forms #default #merge #overwrite #warn
    #error (e.g. "#default nu 1e-6;").

    Duplicate keywords follow the input mode: merge (the default) merges two
    dictionaries recursively and replaces anything else in place; overwrite
    replaces; protect keeps the first; warn keeps the first with a warning;
    error is fatal.

    Macros in primitive entries ($a, $a.b, $..a, $:a.b, ${a.b}, nested
    ${$name.x}) are replaced by the tokens of the entry they name (searched with
    dictionary::findScoped from the dictionary being read), or by the tokenised
    value of an environment variable. An entry that is exactly one macro naming
    a dictionary ("foo $bar;") becomes a copy of that dictionary; a dictionary
    named inside a longer entry is inserted as "{ ... }".

    Limits (each level of nesting is a level of recursion): dictionaries nest at
    most 128 levels deep, also when a macro copies one into another; brackets
    ( ) { } inside one entry and ${...} inside ${...} nest at most 128 levels;
    #include nests at most 64 files deep, and a file that includes itself,
    directly or through others, is an error naming the chain. A number that
    does not fit a double (1e999) is an error at its entry. Keyword lookups
    go through an index (dictionary::findLiteral), so reading is linear in the
    size of the input.
\*---------------------------------------------------------------------------*/
#pragma once

#include "dictionary.H"

#include <filesystem>
#include <memory>
#include <string>

namespace sph
{

//- Parse 'text' as the file 'fileName' into 'top' (which must be empty),
//  with $FOAM_CASE / <case> resolved to 'caseDir' (made absolute, as OpenFOAM's)
void parseDictionaryText(dictionary& top,
                         const std::string& text,
                         const std::string& fileName,
                         const std::filesystem::path& caseDir);

//- Read a whole (regular) file into 'text'; false if it cannot be read
bool readTextFile(const std::filesystem::path& file, std::string& text);

//- Why an existing 'file' cannot be read, to append to a "Cannot open" message:
//  ": it is a directory, not a file", ": it is a broken symbolic link ..."; ""
//  if it does not exist (the message says so already)
std::string unreadableReason(const std::filesystem::path& file);

//- A deep copy of an entry (defined in dictionary.C)
std::unique_ptr<entry> cloneEntry(const entry& e);

//- Make 'e' (an entry of 'd') belong to 'd': its dictionary, if any, gets 'd' as
//  parent and its name and scope from 'd' (defined in dictionary.C)
void adoptEntry(dictionary& d, entry& e);

//- Does 'key' match the regular expression 'pattern' entirely
//  (POSIX extended, as OpenFOAM's keyword patterns)? False if it is invalid.
bool patternMatches(const std::string& pattern, const std::string& key);

} // namespace sph
