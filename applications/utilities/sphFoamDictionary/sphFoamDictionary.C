/*---------------------------------------------------------------------------*\
  sph4foam: sphFoamDictionary

Description
    Reads a dictionary as sph4foam's solvers do (includes, macros, #remove,
    #inputMode, merges expanded) and prints it, like OpenFOAM's foamDictionary:

        sphFoamDictionary [OPTIONS] FILE

        -expand              print the whole expanded dictionary (the default)
        -entry <key>         only the entry <key>; scoped keys as in macros:
                             a.b, a/b, :a.b
        -value               with -entry: print the value only
        -keywords            print the keywords (of -entry's dictionary if given)
        -type <type>         with -entry: convert the value as the solvers do and
                             print it; <type>: scalar label int bool word vector
                             scalarList labelList wordList vectorList
        -check-keys <a,b,..> fatal error at the first keyword (of -entry's
                             dictionary if given) not in the list
        -help                print this and exit

    A fatal error is reported in OpenFOAM's layout on stderr; exit status 1.
\*---------------------------------------------------------------------------*/
#include "dictionary.H"

#include <cstdio>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace sph;

namespace
{

const char* const usageText =
R"(Usage: sphFoamDictionary [OPTIONS] FILE

Read, expand and print an OpenFOAM dictionary as sph4foam reads it
(#include, $macros, #remove, #inputMode and duplicate keywords expanded).

Options:
  -expand              Print the whole expanded dictionary (the default)
  -entry <key>         Print only the entry <key> (scoped: a.b, a/b, :a.b)
  -value               With -entry: print the value only
  -keywords            Print the keywords (of the -entry dictionary if given)
  -type <type>         With -entry: convert the value and print it; <type> is one of
                       scalar label int bool word vector
                       scalarList labelList wordList vectorList
  -check-keys <a,b,..> Fatal error at the first keyword (of the -entry dictionary
                       if given) that is not in the comma-separated list
  -help                Print this help and exit

On a fatal error the OpenFOAM-style report goes to stderr and the exit status is 1.
)";

struct Options
{
    bool value = false;
    bool keywords = false;
    std::string entry;
    std::string type;
    std::string checkKeys;
    bool hasCheckKeys = false;
    std::string file;
};

[[noreturn]] void usageError(const std::string& message)
{
    std::cerr << "sphFoamDictionary: " << message << "\n\n" << usageText;
    std::exit(1);
}

Options parseOptions(int argc, char** argv)
{
    Options opts;
    std::vector<std::string> args(argv + 1, argv + argc);
    for (std::size_t i = 0; i < args.size(); ++i)
    {
        const std::string& a = args[i];
        auto param = [&]() -> std::string
        {
            if (i + 1 >= args.size()) usageError("option " + a + " needs a value");
            return args[++i];
        };
        if (a == "-help" || a == "--help" || a == "-h") { std::cout << usageText; std::exit(0); }
        else if (a == "-expand") {}
        else if (a == "-value") opts.value = true;
        else if (a == "-keywords") opts.keywords = true;
        else if (a == "-entry") opts.entry = param();
        else if (a == "-type") opts.type = param();
        else if (a == "-check-keys") { opts.checkKeys = param(); opts.hasCheckKeys = true; }
        else if (!a.empty() && a[0] == '-') usageError("unknown option " + a);
        else if (opts.file.empty()) opts.file = a;
        else usageError("more than one FILE given");
    }
    if (opts.file.empty()) usageError("no FILE given");
    if (!opts.type.empty() && opts.entry.empty()) usageError("-type needs -entry");
    return opts;
}

std::vector<std::string> splitCommas(const std::string& s)
{
    std::vector<std::string> parts;
    std::stringstream in(s);
    std::string part;
    while (std::getline(in, part, ','))
    {
        if (!part.empty()) parts.push_back(part);
    }
    return parts;
}

std::string show(scalar v)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}
std::string show(label v) { return std::to_string(v); }
std::string show(int v) { return std::to_string(v); }
std::string show(bool v) { return v ? "true" : "false"; }
std::string show(const word& v) { return v; }
std::string show(const Vec3& v) { return "(" + show(v.x) + " " + show(v.y) + " " + show(v.z) + ")"; }

template<class T>
std::string show(const std::vector<T>& list)
{
    std::string out = std::to_string(list.size()) + "(";
    for (std::size_t i = 0; i < list.size(); ++i)
    {
        out += (i ? " " : "") + show(list[i]);
    }
    return out + ")";
}

template<class T>
std::string converted(const entry& e, const dictionary& owner)
{
    return show(convertTokens<T>(e, owner));
}

//- The -type conversion of an entry, printed
std::string convertedValue(const std::string& type, const entry& e, const dictionary& owner)
{
    using Converter = std::string (*)(const entry&, const dictionary&);
    static const std::map<std::string, Converter> converters = {
        {"scalar", &converted<scalar>},
        {"label", &converted<label>},
        {"int", &converted<int>},
        {"bool", &converted<bool>},
        {"word", &converted<word>},
        {"vector", &converted<Vec3>},
        {"scalarList", &converted<std::vector<scalar>>},
        {"labelList", &converted<std::vector<label>>},
        {"wordList", &converted<std::vector<word>>},
        {"vectorList", &converted<std::vector<Vec3>>},
    };
    const auto it = converters.find(type);
    if (it == converters.end())
    {
        std::vector<std::string> names;
        for (const auto& c : converters) names.push_back(c.first);
        fatalError("Unknown -type '" + type + "'; valid types: " + [&]
        {
            std::string all;
            for (const auto& n : names) all += " " + n;
            return all;
        }());
    }
    return it->second(e, owner);
}

//- The dictionary holding the entry (for messages and conversions)
const dictionary& ownerOf(const entry& e, const dictionary& top)
{
    // A scoped entry's owner: its dictionary is the parent of its sub-dictionary
    // or, for a primitive entry, the dictionary that holds it - found by search.
    std::vector<const dictionary*> stack{&top};
    while (!stack.empty())
    {
        const dictionary* d = stack.back();
        stack.pop_back();
        for (const auto& child : d->entries_)
        {
            if (child.get() == &e) return *d;
            if (child->isDict()) stack.push_back(&child->dict());
        }
    }
    return top;
}

int run(const Options& opts)
{
    const dictionary dict = dictionary::read(opts.file);

    const entry* selected = nullptr;
    if (!opts.entry.empty())
    {
        selected = dict.findScoped(opts.entry, false);
        if (!selected && opts.entry.find_first_of(".:/") == std::string::npos)
        {
            selected = &dict.lookupEntry(opts.entry);   // fatal: "Entry 'x' not found ..."
        }
        if (!selected)
        {
            fatalIOError("Cannot find entry '" + opts.entry + "' in dictionary \""
                         + dict.name() + "\"", dict.location(), "");
        }
    }
    const dictionary* scope = (selected && selected->isDict()) ? &selected->dict() : &dict;

    if (opts.hasCheckKeys)
    {
        scope->checkKeys(splitCommas(opts.checkKeys));
    }

    if (!opts.type.empty())
    {
        std::cout << convertedValue(opts.type, *selected, ownerOf(*selected, dict)) << "\n";
    }
    else if (opts.keywords)
    {
        for (const word& key : scope->toc()) std::cout << key << "\n";
    }
    else if (selected)
    {
        std::cout << (opts.value ? valueString(*selected) : toString(*selected));
        if (opts.value && !selected->isDict()) std::cout << "\n";
    }
    else if (!opts.hasCheckKeys)
    {
        std::cout << dict.toString(true);
    }
    return 0;
}

} // namespace


int main(int argc, char** argv)
try
{
    return run(parseOptions(argc, argv));
}
catch (...)
{
    return fatalExit();
}
