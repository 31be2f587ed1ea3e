/*---------------------------------------------------------------------------*\
  sph4foam: fatal errors in OpenFOAM's style.

  Every user-facing error is a sph::FatalError exception; applications catch it
  in main(), print it with report() and exit 1, so that a log reads like an
  OpenFOAM one:

      --> FOAM FATAL IO ERROR: (openfoam-2212)
      Unknown kernel type 'quintik'

      Valid kernel types : 4 ( cubic quintic wendlandC2 wendlandC4 )

      file: case/system/sphSchemes.kernel at line 23.

          From sph::kernelNew(const dictionary&)

      FOAM exiting

  An IO error names the file, line and entry; a plain error has no location.
\*---------------------------------------------------------------------------*/
#pragma once

#include <exception>
#include <filesystem>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sph
{

//- Where something was read from: file and 1-based line (0: unknown)
struct SourceLocation
{
    std::string file;
    int line = 0;
};

class FatalError : public std::runtime_error
{
public:
    FatalError(const std::string& message, const std::string& function = "");

    //- An IO error: the dictionary entry (scoped name, e.g. "controlDict.endTime")
    //  at a file and line, with optional valid choices for a keyword.
    FatalError(const std::string& message,
               const SourceLocation& where,
               const std::string& entry,
               const std::vector<std::string>& validChoices = {},
               const std::string& function = "");

    bool isIO() const { return isIO_; }
    const std::string& message() const { return message_; }
    const SourceLocation& where() const { return where_; }
    const std::string& entry() const { return entry_; }
    const std::vector<std::string>& validChoices() const { return choices_; }

    //- Print in OpenFOAM's layout (the block shown in the file header)
    void report(std::ostream& os) const;

private:
    bool isIO_ = false;
    std::string message_;
    std::string function_;
    SourceLocation where_;
    std::string entry_;
    std::vector<std::string> choices_;
};

//- Shorthands that throw
[[noreturn]] void fatalError(const std::string& message, const std::string& function = "");
[[noreturn]] void fatalIOError(const std::string& message,
                               const SourceLocation& where,
                               const std::string& entry,
                               const std::vector<std::string>& validChoices = {},
                               const std::string& function = "");

//- "cannot write <path>: <cause of errno>. <fix>": the message of a failed file
//  operation (action: "write", "read", "create", ...), with the fix for the usual
//  causes (read-only or full file system, no permission)
std::string fileErrorMessage(const std::string& action, const std::filesystem::path& path, int err);

//- Any exception as a FatalError: a FatalError as it is; a filesystem_error
//  naming its path and the system's cause; bad_alloc as out of memory; any
//  other std::exception with its text
FatalError toFatalError(const std::exception_ptr& e);

//- The one handler of every application's main (a function-try-block):
//      int main(int argc, char** argv) try { ... } catch (...) { return fatalExit(); }
//  reports the current exception in OpenFOAM's layout and returns the exit code
//  1 (a parallel run: Pstream::fatalExit)
int fatalExit();

//- Non-fatal warning in OpenFOAM's layout ("--> FOAM Warning :") on the given stream
void warning(std::ostream& os, const std::string& message, const std::string& function = "");

//- Build a message with stream syntax: fatalError(msg() << "bad " << x)
class msg
{
public:
    template<class T> msg& operator<<(const T& v) { os_ << v; return *this; }
    operator std::string() const { return os_.str(); }
    std::string str() const { return os_.str(); }
private:
    std::ostringstream os_;
};

} // namespace sph
