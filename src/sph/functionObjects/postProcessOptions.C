#include "postProcessOptions.H"
#include "error.H"
#include "timeSelection.H"

#include <algorithm>
#include <sstream>

namespace sph
{

namespace fs = std::filesystem;

void addPostProcessOptions(argList& args)
{
    args.addBoolOption("postProcess", "Execute function objects on the written times and exit");
    args.addOption("func", "name", "-postProcess: only the function object <name> of 'functions'");
    args.addOption("funcs", "list", "-postProcess: only these function objects, e.g. '(probes1 slice)'");
    args.addOption("dict", "file", "-postProcess: the 'functions' of <file> (absolute or relative to the case) "
                   "instead of system/controlDict's");
    addTimeOptions(args);
}

void checkPostProcessOptions(const argList& args)
{
    if (args.found("postProcess")) return;
    for (const char* o : {"func", "funcs", "dict", "time", "latestTime"})
        if (args.found(o))
            fatalError(std::string("-") + o + " selects what sphFoam -postProcess runs: add -postProcess "
                       "(a run takes its function objects from system/controlDict and its start from startFrom)",
                       args.executable());
}

std::vector<word> selectedFunctionNames(const argList& args)
{
    std::vector<word> names;
    auto add = [&](const word& n) { if (std::find(names.begin(), names.end(), n) == names.end()) names.push_back(n); };
    if (args.found("func")) add(args.option("func"));
    if (args.found("funcs"))
    {
        // OpenFOAM's word list '(a b)'; the brackets are optional
        std::string list = args.option("funcs");
        for (char& c : list) if (c == '(' || c == ')' || c == ',') c = ' ';
        std::istringstream is(list);
        word n;
        bool any = false;
        while (is >> n) { add(n); any = true; }
        if (!any) fatalError("-funcs '" + args.option("funcs") + "' names no function object: give e.g. "
                             "-funcs '(probes1 slice)'", args.executable());
    }
    return names;
}

functionObjectList postProcessFunctions(const argList& args, const fs::path& caseDir, const dictionary& controlDict)
{
    const std::vector<word> names = selectedFunctionNames(args);
    if (!args.found("dict")) return functionObjectList(controlDict, names);
    fs::path file = args.option("dict");
    if (file.is_relative()) file = caseDir / file;
    if (!fs::is_regular_file(file))
        fatalError("-dict " + args.option("dict") + ": " + file.string() + " does not exist (a relative "
                   "path is taken from the case directory)", args.executable());
    const dictionary d = dictionary::read(file);
    if (!d.findDict("functions"))
        fatalIOError("-dict " + file.string() + " has no 'functions' dictionary: it holds the function objects, "
                     "functions { <name> { type ...; } }", d.location(), "functions");
    return functionObjectList(d, names);
}

} // namespace sph
