#include "argList.H"
#include "error.H"

#include <cctype>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <unistd.h>

namespace sph
{

argList::argList(int argc, char** argv, std::string executable, std::string synopsis)
    : raw_(argv + 1, argv + argc), exe_(std::move(executable)), synopsis_(std::move(synopsis))
{
    addOption("case", "dir", "Case directory (default: the current directory)");
    addBoolOption("parallel", "Run in parallel (under mpirun)");
    addBoolOption("help", "Print the usage and exit");
}

void argList::addBoolOption(const std::string& name, const std::string& usage)
{
    options_.push_back({name, "", usage});
}

void argList::addOption(const std::string& name, const std::string& param, const std::string& usage)
{
    options_.push_back({name, param, usage});
}

void argList::addArgument(const std::string& name, const std::string& usage)
{
    args_.push_back({name, "", usage});
}

void argList::parse()
{
    for (std::size_t i = 0; i < raw_.size(); ++i)
    {
        const std::string& a = raw_[i];
        if (a.size() > 1 && a[0] == '-' && !(a.size() > 1 && (std::isdigit(a[1]) || a[1] == '.')))
        {
            std::string name = a.substr(a[1] == '-' ? 2 : 1);
            if (name == "doc" || name == "h") name = "help";
            const opt* found = nullptr;
            for (const auto& o : options_) if (o.name == name) found = &o;
            if (!found)
            {
                std::vector<std::string> names;
                for (const auto& o : options_) names.push_back("-" + o.name);
                std::cerr << "\n--> FOAM FATAL ERROR:\nUnknown option '" << a << "' for " << exe_
                          << "\n\nValid options : " << names.size() << " (";
                for (const auto& n : names) std::cerr << ' ' << n;
                std::cerr << " )\n\nUse -help for the usage.\n\nFOAM exiting\n\n";
                std::exit(1);
            }
            if (found->param.empty()) values_[name] = "";
            else
            {
                if (i + 1 >= raw_.size())
                {
                    std::cerr << "\n--> FOAM FATAL ERROR:\nOption '" << a << "' needs a value <"
                              << found->param << ">\n\nFOAM exiting\n\n";
                    std::exit(1);
                }
                values_[name] = raw_[++i];
            }
        }
        else positional_.push_back(a);
    }
    if (found("help"))
    {
        printHelp(std::cout);
        std::exit(0);
    }
    // copies started by mpirun without -parallel would each run the whole case
    // serially, all writing the same files
    const auto envInt = [](std::initializer_list<const char*> names)
    {
        for (const char* n : names) if (const char* v = std::getenv(n)) return std::atoi(v);
        return -1;
    };
    const int launched = envInt({"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "MV2_COMM_WORLD_SIZE"});
    if (launched > 1 && !found("parallel"))
    {
        if (envInt({"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK", "MV2_COMM_WORLD_RANK"}) <= 0)
            std::cerr << "\n--> FOAM FATAL ERROR:\n" << exe_ << " started by mpirun on " << launched
                      << " ranks without -parallel: add -parallel (mpirun -np " << launched << " " << exe_
                      << " -parallel), or run it without mpirun\n\nFOAM exiting\n\n";
        std::exit(1);
    }
    if (positional_.size() != args_.size())
    {
        std::cerr << "\n--> FOAM FATAL ERROR:\nWrong number of arguments: expected " << args_.size()
                  << ", found " << positional_.size() << "\n\nUse -help for the usage.\n\nFOAM exiting\n\n";
        std::exit(1);
    }
    namespace fs = std::filesystem;
    fs::path c = found("case") ? fs::path(option("case")) : fs::current_path();
    case_ = fs::weakly_canonical(fs::absolute(c));
    if (!fs::is_directory(case_))
    {
        std::cerr << "\n--> FOAM FATAL ERROR:\nCase directory " << case_ << " does not exist"
                  << "\n\nFOAM exiting\n\n";
        std::exit(1);
    }
}

const std::string& argList::option(const std::string& name) const
{
    auto it = values_.find(name);
    if (it == values_.end()) fatalError("option -" + name + " not given", exe_);
    return it->second;
}

std::string argList::optionOrDefault(const std::string& name, const std::string& deflt) const
{
    auto it = values_.find(name);
    return it == values_.end() ? deflt : it->second;
}

std::string argList::commandLine() const
{
    std::string s = exe_;
    for (const auto& r : raw_) s += " " + r;
    return s;
}

void argList::printHelp(std::ostream& os) const
{
    os << "\nUsage: " << exe_ << " [OPTIONS]";
    for (const auto& a : args_) os << " <" << a.name << ">";
    os << "\n";
    for (const auto& a : args_) os << "  <" << std::left << std::setw(20) << (a.name + ">") << a.usage << "\n";
    os << "Options:\n";
    for (const auto& o : options_)
    {
        std::string lhs = "-" + o.name + (o.param.empty() ? "" : " <" + o.param + ">");
        os << "  " << std::left << std::setw(24) << lhs << o.usage << "\n";
    }
    os << "\n" << synopsis_ << "\n\nUsing: sph4foam (OpenFOAM-style SPH for liquid atomization)\n\n";
}

void printBanner(std::ostream& os, const argList& args)
{
    char host[256] = {0};
    gethostname(host, sizeof(host) - 1);
    const std::time_t now = std::time(nullptr);
    char date[64];
    std::strftime(date, sizeof(date), "%b %d %Y  %H:%M:%S", std::localtime(&now));
    os << "/*---------------------------------------------------------------------------*\\\n"
       << "  =========                 |\n"
       << "  \\\\      /  F ield         | sph4foam: SPH for liquid atomization\n"
       << "   \\\\    /   O peration     | in the OpenFOAM ecosystem\n"
       << "    \\\\  /    A nd           |\n"
       << "     \\\\/     M anipulation  |\n"
       << "\\*---------------------------------------------------------------------------*/\n"
       << "Build  : sph4foam\n"
       << "Exec   : " << args.commandLine() << "\n"
       << "Date   : " << date << "\n"
       << "Host   : " << host << "\n"
       << "PID    : " << getpid() << "\n"
       << "Case   : " << args.casePath().string() << "\n"
       << "nProcs : 1\n"
       << "\n// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //\n";
}

} // namespace sph
