/*---------------------------------------------------------------------------*\
  sph4foam: the parsing helpers shared by foamFile.C and polyMesh.C (internal
  to src/sph/foam; not an interface).
\*---------------------------------------------------------------------------*/
#pragma once

#include "polyMesh.H"

#include <cstddef>
#include <string>

namespace sph
{
namespace foam
{
namespace parse
{

//- The function name in this directory's error messages
inline const char* const fn = "sph::foam::polyMesh";

//- An error in file f at text position pos, naming the entry 'what'
[[noreturn]] void fileFatal(const foamFile& f, std::size_t pos, const std::string& what,
                            const std::string& message);
//- Skip white space and C/C++ comments
void skipSpace(const std::string& t, std::size_t& p);
//- The text at p, quoted, for messages
std::string near(const std::string& t, std::size_t p);
void expectChar(const foamFile& f, std::size_t& p, char c, const std::string& what);
label parseLabel(const foamFile& f, std::size_t& p, const std::string& what);
scalar parseScalar(const foamFile& f, std::size_t& p, const std::string& what);
//- The list size and its opening delimiter ('(', '{' or '\0' for an empty binary list)
char listStart(const foamFile& f, std::size_t& p, const std::string& what, label& n);
//- Only white space and comments may follow p
void expectEnd(const foamFile& f, std::size_t p, const std::string& what);

} // namespace parse
} // namespace foam
} // namespace sph
