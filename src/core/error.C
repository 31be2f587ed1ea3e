/*---------------------------------------------------------------------------*\
  sph4foam: fatal errors in OpenFOAM's style (see error.H for the layout).
\*---------------------------------------------------------------------------*/
#include "error.H"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <new>
#include <system_error>

namespace sph
{

namespace
{

//- "file.entry at line L." / "file.entry." when the line is unknown
std::string locationLine(const SourceLocation& where, const std::string& entry)
{
    std::string text = where.file;
    if (!entry.empty())
    {
        text += (text.empty() ? "" : ".") + entry;
    }
    if (where.line > 0)
    {
        text += " at line " + std::to_string(where.line);
    }
    return text + ".";
}

//- "N ( a b c )", sorted like OpenFOAM's word lists of choices
std::string choicesList(std::vector<std::string> choices)
{
    std::sort(choices.begin(), choices.end());
    std::string text = std::to_string(choices.size()) + " (";
    for (const std::string& c : choices)
    {
        text += " " + c;
    }
    return text + " )";
}

std::string ioSummary(const std::string& message,
                      const SourceLocation& where,
                      const std::string& entry,
                      const std::vector<std::string>& choices)
{
    std::string text = message;
    if (!choices.empty())
    {
        text += "\nValid choices : " + choicesList(choices);
    }
    return text + "\nfile: " + locationLine(where, entry);
}

} // namespace


FatalError::FatalError(const std::string& message, const std::string& function)
:
    std::runtime_error(message),
    isIO_(false),
    message_(message),
    function_(function)
{}


FatalError::FatalError(const std::string& message,
                       const SourceLocation& where,
                       const std::string& entry,
                       const std::vector<std::string>& validChoices,
                       const std::string& function)
:
    std::runtime_error(ioSummary(message, where, entry, validChoices)),
    isIO_(true),
    message_(message),
    function_(function),
    where_(where),
    entry_(entry),
    choices_(validChoices)
{}


void FatalError::report(std::ostream& os) const
{
    os << "\n--> FOAM FATAL " << (isIO_ ? "IO ERROR:" : "ERROR:") << "\n"
       << message_ << "\n\n";

    if (isIO_)
    {
        if (!choices_.empty())
        {
            os << "Valid choices : " << choicesList(choices_) << "\n\n";
        }
        os << "file: " << locationLine(where_, entry_) << "\n\n";
    }

    if (!function_.empty())
    {
        os << "    From " << function_ << "\n\n";
    }

    os << "FOAM exiting\n\n";
    os.flush();
}


void fatalError(const std::string& message, const std::string& function)
{
    throw FatalError(message, function);
}


void fatalIOError(const std::string& message,
                  const SourceLocation& where,
                  const std::string& entry,
                  const std::vector<std::string>& validChoices,
                  const std::string& function)
{
    throw FatalError(message, where, entry, validChoices, function);
}


std::string fileErrorMessage(const std::string& action, const std::filesystem::path& path, int err)
{
    // the directory to look at: not a hidden temporary one being written
    std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : path;
    if (dir.filename().string().rfind('.', 0) == 0 && dir.has_parent_path()) dir = dir.parent_path();
    std::string fix;
    switch (err)
    {
        case EROFS:
            fix = "the file system is mounted read-only: run the case on a writable one (copy the case), or "
                  "remount it read-write";
            break;
        case ENOSPC:
        case EDQUOT:
            fix = "the file system is full (df " + dir.string() + "): free space, or write less (a larger "
                  "writeInterval, purgeWrite, particleFormats (vtkhdf) in system/controlDict)";
            break;
        case EACCES:
        case EPERM:
            fix = "no permission: check the owner and mode of " + dir.string() + " (ls -ld)";
            break;
        case ENOENT:
            fix = "a directory on the path does not exist: check the case directory";
            break;
        default:
            fix = "check the file system of " + dir.string();
    }
    return "cannot " + action + " " + path.string() + ": " + std::strerror(err) + "\n" + fix;
}


FatalError toFatalError(const std::exception_ptr& e)
{
    try
    {
        std::rethrow_exception(e);
    }
    catch (const FatalError& err)
    {
        return err;
    }
    catch (const std::filesystem::filesystem_error& err)
    {
        // "filesystem error: cannot create directories: Read-only file system [path]":
        // a read (open, status, iterate) or else a write
        const std::string what = err.what();
        const bool read = what.find("status") != std::string::npos || what.find("open dir") != std::string::npos
                       || what.find("iterat") != std::string::npos;
        const std::filesystem::path p = err.path1().empty() ? err.path2() : err.path1();
        return FatalError(fileErrorMessage(read ? "read" : "write", p, err.code().value()), "main");
    }
    catch (const std::bad_alloc&)
    {
        return FatalError("out of memory: the case needs more memory than this machine gives the process; run "
                          "it in parallel (more ranks), on a coarser lattice, or with a larger memory limit",
                          "main");
    }
    catch (const std::system_error& err)
    {
        return FatalError(std::string("system error: ") + err.what() + " (" + err.code().message() + ")", "main");
    }
    catch (const std::exception& err)
    {
        return FatalError(std::string("unexpected error: ") + err.what(), "main");
    }
    catch (...)
    {
        return FatalError("unexpected error of an unknown kind", "main");
    }
}


int fatalExit()
{
    std::cout.flush();
    toFatalError(std::current_exception()).report(std::cerr);
    return 1;
}


void warning(std::ostream& os, const std::string& message, const std::string& function)
{
    os << "--> FOAM Warning :\n";
    if (!function.empty())
    {
        os << "    From " << function << "\n";
    }
    std::string::size_type start = 0;
    while (start <= message.size())
    {
        const std::string::size_type end = message.find('\n', start);
        os << "    " << message.substr(start, end - start) << "\n";
        if (end == std::string::npos) break;
        start = end + 1;
    }
    os.flush();
}

} // namespace sph
