/*---------------------------------------------------------------------------*\
  sph4foam: the command line of sphFoam -postProcess (which function objects,
  from which dictionary, on which times).

Description
    -func NAME, -funcs '(a b)', -dict FILE, -time RANGES, -latestTime, as in
    OpenFOAM's postProcess; see the Usage block of functionObject.H.

Usage
    addPostProcessOptions(args);            // before args.parse()
    args.parse();
    checkPostProcessOptions(args);          // -func etc. only with -postProcess
    functionObjectList f = postProcessFunctions(args, caseDir, rt.controlDict());
    for (const auto& [t, name] : selectTimes(args, listTimes(caseDir), timeDefault::all)) ...
\*---------------------------------------------------------------------------*/
#pragma once

#include "argList.H"
#include "functionObject.H"

#include <filesystem>

namespace sph
{

//- Declare -postProcess, -func, -funcs, -dict, -time and -latestTime
void addPostProcessOptions(argList& args);

//- Fatal when -func, -funcs, -dict, -time or -latestTime come without -postProcess
void checkPostProcessOptions(const argList& args);

//- The names -func and -funcs select, in the order given (empty: all)
std::vector<word> selectedFunctionNames(const argList& args);

//- The function objects to run: from -dict's file (absolute or relative to
//  caseDir; fatal if missing or without 'functions') or controlDict, narrowed to
//  -func/-funcs
functionObjectList postProcessFunctions(const argList& args, const std::filesystem::path& caseDir,
                                        const dictionary& controlDict);

} // namespace sph
