/*---------------------------------------------------------------------------*\
  sph4foam: unit tests of the dictionary reader (sphCore: dictionary, error).
  Runs in tests/unit; the corpus is ../data/dictionaries.
\*---------------------------------------------------------------------------*/
#include "dictionary.H"

#include "testHelpers.H"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>

using namespace sph;
namespace fs = std::filesystem;

namespace
{

const fs::path corpus = "../data/dictionaries";

dictionary parse(const std::string& text, const std::string& file = "case/system/testDict")
{
    return dictionary::parse(text, file);
}

using test::fatalOf;

bool contains(const std::string& text, const std::string& part)
{
    return text.find(part) != std::string::npos;
}

#define EXPECT_CONTAINS(text, part) \
    EXPECT_TRUE(contains((text), (part))) << "'" << (part) << "' not in:\n" << (text)

//- The tokens of an entry as written ("( 1 2 )")
std::string writeTokensOf(const dictionary& d, const word& key)
{
    return valueString(d.lookupEntry(key));
}

std::string reportOf(const FatalError& err)
{
    std::ostringstream os;
    err.report(os);
    return os.str();
}

//- A scratch directory, removed at the end of the test
struct TempDir
{
    fs::path path;
    TempDir()
    {
        path = fs::temp_directory_path()
             / ("sphDictTest-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed())
                + "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() { fs::remove_all(path); }
    fs::path write(const std::string& rel, const std::string& text) const
    {
        const fs::path file = path / rel;
        fs::create_directories(file.parent_path());
        std::ofstream(file) << text;
        return file;
    }
};

//- Set an environment variable for the scope of a test
struct ScopedEnv
{
    std::string name;
    std::string old;
    bool had;
    ScopedEnv(const std::string& n, const std::string& value) : name(n)
    {
        const char* v = std::getenv(n.c_str());
        had = v != nullptr;
        if (had) old = v;
        ::setenv(n.c_str(), value.c_str(), 1);
    }
    ~ScopedEnv()
    {
        if (had) ::setenv(name.c_str(), old.c_str(), 1);
        else ::unsetenv(name.c_str());
    }
};

} // namespace


// * * * * * * * * * * * * * * * Errors (error.C) * * * * * * * * * * * * * //

TEST(FatalError, ioReportHasOpenFOAMLayout)
{
    const FatalError err("Unknown kernel 'quintik'", SourceLocation{"case/system/sphSchemes", 23},
                         "kernel", {"quintic", "wendlandC2", "cubic"}, "sph::kernelNew()");
    EXPECT_EQ(reportOf(err),
              "\n--> FOAM FATAL IO ERROR:\n"
              "Unknown kernel 'quintik'\n"
              "\n"
              "Valid choices : 3 ( cubic quintic wendlandC2 )\n"
              "\n"
              "file: case/system/sphSchemes.kernel at line 23.\n"
              "\n"
              "    From sph::kernelNew()\n"
              "\n"
              "FOAM exiting\n"
              "\n");
    EXPECT_TRUE(err.isIO());
    EXPECT_EQ(err.message(), "Unknown kernel 'quintik'");
    EXPECT_EQ(err.entry(), "kernel");
    EXPECT_EQ(err.where().line, 23);
    EXPECT_EQ(err.validChoices().size(), 3u);
}

TEST(FatalError, ioReportWithoutChoicesOrFunction)
{
    const FatalError err("Entry 'endTime' not found", SourceLocation{"controlDict", 1}, "");
    EXPECT_EQ(reportOf(err),
              "\n--> FOAM FATAL IO ERROR:\nEntry 'endTime' not found\n\n"
              "file: controlDict at line 1.\n\nFOAM exiting\n\n");
}

TEST(FatalError, plainReport)
{
    const FatalError err("Cannot allocate particles", "sph::particles::resize");
    EXPECT_FALSE(err.isIO());
    EXPECT_EQ(reportOf(err),
              "\n--> FOAM FATAL ERROR:\nCannot allocate particles\n\n"
              "    From sph::particles::resize\n\nFOAM exiting\n\n");
    EXPECT_EQ(reportOf(FatalError("x")), "\n--> FOAM FATAL ERROR:\nx\n\nFOAM exiting\n\n");
}

TEST(FatalError, whatHasMessageAndLocation)
{
    const FatalError err("Wrong token type", SourceLocation{"a/b", 7}, "sub.key", {"x", "y"});
    const std::string what = err.what();
    EXPECT_CONTAINS(what, "Wrong token type");
    EXPECT_CONTAINS(what, "file: a/b.sub.key at line 7.");
    EXPECT_CONTAINS(what, "2 ( x y )");
}

TEST(FatalError, shorthandsThrow)
{
    EXPECT_THROW(fatalError("boom"), FatalError);
    const FatalError err = fatalOf([] { fatalIOError("bad", SourceLocation{"f", 3}, "e"); });
    EXPECT_TRUE(err.isIO());
    EXPECT_EQ(err.where().file, "f");
    EXPECT_EQ(std::string(FatalError(msg() << "n = " << 3).what()), "n = 3");
}

TEST(FatalError, warningLayout)
{
    std::ostringstream os;
    warning(os, "first line\nsecond line", "sph::f()");
    EXPECT_EQ(os.str(), "--> FOAM Warning :\n    From sph::f()\n    first line\n    second line\n");
}


// * * * * * * * * * * * * * * * Primitive values * * * * * * * * * * * * * //

TEST(Dictionary, scalarsLabelsWords)
{
    const dictionary d = parse(
        "a 1.5; b -2e-3; c .25; d 3.; e 42; f -7; big 123456789012; w word; s \"a string\";"
        "div div(phi,U); dotted a.b:c<d>;");
    EXPECT_DOUBLE_EQ(d.get<scalar>("a"), 1.5);
    EXPECT_DOUBLE_EQ(d.get<scalar>("b"), -2e-3);
    EXPECT_DOUBLE_EQ(d.get<scalar>("c"), 0.25);
    EXPECT_DOUBLE_EQ(d.get<scalar>("d"), 3.0);
    EXPECT_DOUBLE_EQ(d.get<scalar>("e"), 42.0);      // an integer is a scalar too
    EXPECT_FLOAT_EQ(d.get<float>("a"), 1.5f);
    EXPECT_EQ(d.get<int>("e"), 42);
    EXPECT_EQ(d.get<label>("f"), -7);
    EXPECT_EQ(d.get<label>("big"), 123456789012LL);
    EXPECT_EQ(d.get<word>("w"), "word");
    EXPECT_EQ(d.get<word>("s"), "a string");
    EXPECT_EQ(d.get<word>("div"), "div(phi,U)");
    EXPECT_EQ(d.get<word>("dotted"), "a.b:c<d>");
}

TEST(Dictionary, intOutOfRangeAndScalarAsLabel)
{
    const dictionary d = parse("big 123456789012;\nhalf 2.5;");
    EXPECT_CONTAINS(fatalOf([&] { d.get<int>("big"); }).message(), "out of range");
    const FatalError err = fatalOf([&] { d.get<label>("half"); });
    EXPECT_EQ(err.message(), "Wrong token type - expected label, found scalar 2.5");
    EXPECT_EQ(err.where().line, 2);
}

TEST(Dictionary, switches)
{
    const dictionary d = parse(
        "a on; b off; c yes; d no; e true; f false; g y; h n; i none; j 1; k 0; bad maybe;");
    for (const char* key : {"a", "c", "e", "g", "j"}) EXPECT_TRUE(d.get<bool>(key)) << key;
    for (const char* key : {"b", "d", "f", "h", "i", "k"}) EXPECT_FALSE(d.get<bool>(key)) << key;
    EXPECT_CONTAINS(fatalOf([&] { d.get<bool>("bad"); }).message(),
                    "Wrong token type - expected bool");
    EXPECT_TRUE(readSwitch("on"));
    EXPECT_FALSE(readSwitch("none"));
    EXPECT_THROW(readSwitch("On"), std::invalid_argument);
    EXPECT_THROW(readSwitch("maybe"), std::invalid_argument);
}

TEST(Dictionary, vectorsAndLists)
{
    const dictionary d = parse(
        "g (0 -9.81 0);\n"
        "plain (1 2 3);\n"
        "counted 3(1 2 3);\n"
        "typed List<scalar> 3(1 2.5 3);\n"
        "typedNoCount List<scalar> (4 5);\n"
        "uniform 3{0.5};\n"
        "uniformTyped List<scalar> 2{7};\n"
        "labels List<label> 4(1 2 3 4);\n"
        "words (water air \"quoted word\");\n"
        "typedWords List<word> 2(a b);\n"
        "points List<vector> 2((0 0 0)(1 1 1));\n"
        "pointsPlain ((1 2 3) (4 5 6));\n"
        "uniformPoints 2{(1 2 3)};\n"
        "empty ();\n"
        "emptyCounted 0();\n");
    EXPECT_EQ(d.get<Vec3>("g"), Vec3(0, -9.81, 0));
    EXPECT_EQ(d.get<std::vector<scalar>>("plain"), (std::vector<scalar>{1, 2, 3}));
    EXPECT_EQ(d.get<std::vector<scalar>>("counted"), (std::vector<scalar>{1, 2, 3}));
    EXPECT_EQ(d.get<std::vector<scalar>>("typed"), (std::vector<scalar>{1, 2.5, 3}));
    EXPECT_EQ(d.get<std::vector<scalar>>("typedNoCount"), (std::vector<scalar>{4, 5}));
    EXPECT_EQ(d.get<std::vector<scalar>>("uniform"), (std::vector<scalar>{0.5, 0.5, 0.5}));
    EXPECT_EQ(d.get<std::vector<scalar>>("uniformTyped"), (std::vector<scalar>{7, 7}));
    EXPECT_EQ(d.get<std::vector<label>>("labels"), (std::vector<label>{1, 2, 3, 4}));
    EXPECT_EQ(d.get<std::vector<word>>("words"), (std::vector<word>{"water", "air", "quoted word"}));
    EXPECT_EQ(d.get<std::vector<word>>("typedWords"), (std::vector<word>{"a", "b"}));
    EXPECT_EQ(d.get<std::vector<Vec3>>("points"), (std::vector<Vec3>{{0, 0, 0}, {1, 1, 1}}));
    EXPECT_EQ(d.get<std::vector<Vec3>>("pointsPlain"), (std::vector<Vec3>{{1, 2, 3}, {4, 5, 6}}));
    EXPECT_EQ(d.get<std::vector<Vec3>>("uniformPoints"), (std::vector<Vec3>{{1, 2, 3}, {1, 2, 3}}));
    EXPECT_TRUE(d.get<std::vector<scalar>>("empty").empty());
    EXPECT_TRUE(d.get<std::vector<label>>("emptyCounted").empty());
}

TEST(Dictionary, badListsAndVectors)
{
    const dictionary d = parse(
        "short (1 2);\nlong (1 2 3 4);\nmiscounted 3(1 2);\nwordy (1 a 3);\nnotList 5;\n");
    EXPECT_EQ(fatalOf([&] { d.get<Vec3>("short"); }).message(),
              "Wrong token type - expected scalar, found punctuation ')'");
    EXPECT_CONTAINS(fatalOf([&] { d.get<Vec3>("long"); }).message(), "exactly 3 components");
    const FatalError miscounted = fatalOf([&] { d.get<std::vector<scalar>>("miscounted"); });
    EXPECT_EQ(miscounted.message(), "List size 3 does not match the 2 elements given");
    EXPECT_EQ(miscounted.where().line, 3);
    EXPECT_EQ(fatalOf([&] { d.get<std::vector<scalar>>("wordy"); }).message(),
              "Wrong token type - expected scalar, found word 'a'");
    EXPECT_EQ(fatalOf([&] { d.get<std::vector<label>>("notList"); }).message(),
              "Wrong token type - expected list, found label 5");
}

TEST(Dictionary, dimensionedEntries)
{
    const dictionary d = parse(
        "nu [0 2 -1 0 0 0 0] 1e-6;\n"
        "nuNamed nu [0 2 -1 0 0 0 0] 2e-6;\n"
        "nuUnits [m^2/s] 3e-6;\n"
        "rho [kg/m^3] 1000;\n"
        "g [0 1 -2 0 0 0 0] (0 -9.81 0);\n"
        "unclosed [0 2 -1 1;\n");
    EXPECT_DOUBLE_EQ(d.get<scalar>("nu"), 1e-6);
    EXPECT_DOUBLE_EQ(d.get<scalar>("nuNamed"), 2e-6);
    EXPECT_DOUBLE_EQ(d.get<scalar>("nuUnits"), 3e-6);
    EXPECT_EQ(d.get<label>("rho"), 1000);
    EXPECT_EQ(d.get<Vec3>("g"), Vec3(0, -9.81, 0));
    EXPECT_CONTAINS(fatalOf([&] { d.get<scalar>("unclosed"); }).message(), "Missing ']'");
    // "[m^2/s]" is cut as OpenFOAM cuts it: '[' "m^2" '/' "s]"
    ASSERT_EQ(d.lookupEntry("nuUnits").tokens().size(), 5u);
    EXPECT_EQ(d.lookupEntry("nuUnits").tokens()[3].text, "s]");
}

TEST(Dictionary, wrongTypeNamesEntryAndLine)
{
    const dictionary d = parse("startTime 0;\n\nendTime abc;\n", "case/system/controlDict");
    const FatalError err = fatalOf([&] { d.get<scalar>("endTime"); });
    EXPECT_TRUE(err.isIO());
    EXPECT_EQ(err.message(), "Wrong token type - expected scalar, found word 'abc'");
    EXPECT_EQ(err.where().file, "case/system/controlDict");
    EXPECT_EQ(err.where().line, 3);
    EXPECT_EQ(err.entry(), "endTime");
    EXPECT_CONTAINS(reportOf(err), "file: case/system/controlDict.endTime at line 3.");
}

TEST(Dictionary, excessTokensAndEmptyEntries)
{
    const dictionary d = parse("deltaT 0.001 0.002;\nempty ;\nendTime 1\ndeltaT2 0.1;\n");
    EXPECT_EQ(fatalOf([&] { d.get<scalar>("deltaT"); }).message(),
              "Entry 'deltaT' has 1 excess tokens in stream: 0.002");
    EXPECT_EQ(fatalOf([&] { d.get<scalar>("empty"); }).message(),
              "Wrong token type - expected scalar, found end of entry");
    // a missing ';' swallows the next line into the entry
    EXPECT_EQ(fatalOf([&] { d.get<scalar>("endTime"); }).message(),
              "Entry 'endTime' has 2 excess tokens in stream: deltaT2 0.1");
    EXPECT_FALSE(d.found("deltaT2"));
}

TEST(Dictionary, stringsAndEscapes)
{
    const dictionary d = parse(
        "q \"say \\\"hi\\\"\";\n"
        "b \"C:\\\\dir\";\n"
        "t \"a\\tb\";\n"
        "c \"first \\\nsecond\";\n"
        "m \"$notAMacro; // not a comment\";\n");
    EXPECT_EQ(d.get<word>("q"), "say \"hi\"");
    EXPECT_EQ(d.get<word>("b"), "C:\\\\dir");     // backslashes are kept, as OpenFOAM does
    EXPECT_EQ(d.get<word>("t"), "a\\tb");
    EXPECT_EQ(d.get<word>("c"), "first \nsecond");
    EXPECT_EQ(d.get<word>("m"), "$notAMacro; // not a comment");
    EXPECT_EQ(d.lookupEntry("q").tokens()[0].type, token::Type::string);
    EXPECT_CONTAINS(d.toString(), "q               \"say \\\"hi\\\"\";\n");
}

TEST(Dictionary, commentsAndLayoutAreInsignificant)
{
    const dictionary a = parse("// line\n/* block\n { not read } */ k /* x */ 1 ; l (1  2);\n");
    const dictionary b = parse("k 1;\nl\n(\n    1 // one\n    2\n);\n");
    EXPECT_TRUE(a == b);
    EXPECT_EQ(a.get<label>("k"), 1);
}

TEST(Dictionary, tokensKeepTheirText)
{
    const dictionary d = parse("a 1e-4; b 2.50; c -0; d 1E5;");
    EXPECT_EQ(d.toString(), "a               1e-4;\n\nb               2.50;\n\nc               -0;\n\n"
                            "d               1E5;\n");
    const token& t = d.lookupEntry("b").tokens()[0];
    EXPECT_EQ(t.type, token::Type::number);
    EXPECT_FALSE(t.isInteger);
    EXPECT_DOUBLE_EQ(t.number, 2.5);
    EXPECT_TRUE(d.lookupEntry("c").tokens()[0].isInteger);
}

TEST(Dictionary, lexicalCornerCases)
{
    const dictionary d = parse("n 1abc; p +3; m -x; w a=b,c; v #{ code $x; #};");
    ASSERT_EQ(d.lookupEntry("n").tokens().size(), 2u);              // number 1, word abc
    EXPECT_EQ(d.lookupEntry("n").tokens()[1].text, "abc");
    EXPECT_TRUE(d.lookupEntry("p").tokens()[0].type == token::Type::punctuation);
    EXPECT_EQ(d.lookupEntry("m").tokens()[0].text, "-");
    EXPECT_EQ(d.get<word>("w"), "a=b,c");
    ASSERT_EQ(d.lookupEntry("v").tokens().size(), 1u);
    EXPECT_EQ(d.lookupEntry("v").tokens()[0].type, token::Type::verbatim);
    EXPECT_EQ(d.lookupEntry("v").tokens()[0].text, " code $x; ");
}


// * * * * * * * * * * * * * * * Structure * * * * * * * * * * * * * * * * //

TEST(Dictionary, headerAndNesting)
{
    const dictionary d = parse(
        "FoamFile\n{\n    version 2.0;\n    object controlDict;\n}\n"
        "functions\n{\n    probes\n    {\n        fields (p U);\n    }\n}\n",
        "case/system/controlDict");
    EXPECT_TRUE(d.isDict("FoamFile"));
    EXPECT_EQ(d.subDict("FoamFile").get<word>("object"), "controlDict");
    EXPECT_EQ(d.toc(), (std::vector<word>{"FoamFile", "functions"}));

    const dictionary& probes = d.subDict("functions").subDict("probes");
    EXPECT_EQ(probes.name(), "case/system/controlDict/functions/probes");
    EXPECT_EQ(probes.scope(), "functions.probes");
    EXPECT_EQ(probes.parent(), &d.subDict("functions"));
    EXPECT_EQ(probes.location().line, 8);
    EXPECT_EQ(probes.location("fields").line, 10);
    EXPECT_EQ(probes.scopedKey("fields"), "functions.probes.fields");

    const std::string without = d.toString();
    EXPECT_FALSE(contains(without, "FoamFile"));
    EXPECT_EQ(without,
              "functions\n{\n    probes\n    {\n        fields          ( p U );\n    }\n}\n");
    EXPECT_EQ(d.toString(true).rfind("FoamFile\n{\n    version         2.0;\n", 0), 0u);
}

TEST(Dictionary, missingEntryAndSubDict)
{
    const dictionary d = parse("startTime 0;\nsub\n{\n    a 1;\n}\n", "case/system/controlDict");
    const FatalError err = fatalOf([&] { d.get<scalar>("endTime"); });
    EXPECT_EQ(err.message(), "Entry 'endTime' not found in dictionary \"case/system/controlDict\"");
    EXPECT_EQ(err.where().file, "case/system/controlDict");
    EXPECT_EQ(err.where().line, 1);

    const FatalError inSub = fatalOf([&] { d.subDict("sub").get<label>("b"); });
    EXPECT_EQ(inSub.message(), "Entry 'b' not found in dictionary \"case/system/controlDict/sub\"");
    EXPECT_EQ(inSub.where().line, 2);
    EXPECT_EQ(inSub.entry(), "sub");

    EXPECT_CONTAINS(fatalOf([&] { d.subDict("startTime"); }).message(), "is not a sub-dictionary");
    EXPECT_CONTAINS(fatalOf([&] { d.subDict("nothing"); }).message(), "Entry 'nothing' not found");
    EXPECT_EQ(fatalOf([&] { d.get<scalar>("sub"); }).message(),
              "Attempt to return dictionary entry 'sub' as a primitive");
    EXPECT_EQ(d.findDict("startTime"), nullptr);
    EXPECT_EQ(d.findEntry("nothing"), nullptr);
}

TEST(Dictionary, defaultsAndReadIfPresent)
{
    const dictionary d = parse("a 2;");
    EXPECT_EQ(d.getOrDefault<label>("a", 5), 2);
    EXPECT_EQ(d.getOrDefault<label>("b", 5), 5);
    EXPECT_EQ(d.getOrDefault<word>("c", "x"), "x");
    scalar v = -1;
    EXPECT_TRUE(d.readIfPresent("a", v));
    EXPECT_DOUBLE_EQ(v, 2);
    EXPECT_FALSE(d.readIfPresent("b", v));
    EXPECT_DOUBLE_EQ(v, 2);
}

TEST(Dictionary, getWordChoices)
{
    const dictionary d = parse("kernel quintik;\ngood cubic;\n", "case/system/sphSchemes");
    const std::vector<word> choices{"quintic", "wendlandC2", "wendlandC4", "cubic"};
    EXPECT_EQ(d.getWord("good", choices), "cubic");
    EXPECT_EQ(d.getWord("missing", choices, "quintic"), "quintic");
    const FatalError err = fatalOf([&] { d.getWord("kernel", choices); });
    EXPECT_EQ(err.message(), "Unknown kernel 'quintik'");
    EXPECT_EQ(err.validChoices(), choices);
    EXPECT_EQ(err.where().line, 1);
    EXPECT_CONTAINS(reportOf(err), "\n\nValid choices : 4 ( cubic quintic wendlandC2 wendlandC4 )\n\n"
                                   "file: case/system/sphSchemes.kernel at line 1.\n");
    EXPECT_THROW(d.getWord("kernel", choices, "cubic"), FatalError);   // present: checked
}

TEST(Dictionary, checkKeys)
{
    const dictionary d = parse(
        "FoamFile { version 2.0; }\napplication sphFoam;\nendTme 1;\nsub { a 1; b 2; }\n");
    EXPECT_NO_THROW(d.checkKeys({"application", "endTme", "sub"}));
    const FatalError err = fatalOf([&] { d.checkKeys({"application", "endTime", "sub"}); });
    EXPECT_CONTAINS(err.message(), "Unknown keyword 'endTme'");
    EXPECT_EQ(err.where().line, 3);
    EXPECT_EQ(err.entry(), "endTme");
    EXPECT_EQ(err.validChoices(), (std::vector<word>{"application", "endTime", "sub"}));
    const FatalError inSub = fatalOf([&] { d.subDict("sub").checkKeys({"a"}); });
    EXPECT_CONTAINS(inSub.message(), "Unknown keyword 'b'");
    EXPECT_EQ(inSub.entry(), "sub.b");
}

TEST(Dictionary, patternKeywords)
{
    const dictionary d = parse(
        "\"(U|p).*\" { solver PCG; }\n"
        "\"U.*\" { solver smooth; }\n"
        "Uexact { solver exact; }\n");
    const entry* e = d.findEntry("Ux");
    ASSERT_NE(e, nullptr);
    EXPECT_TRUE(e->isPattern());
    EXPECT_EQ(e->dict().get<word>("solver"), "smooth");           // last pattern first
    EXPECT_EQ(d.subDict("pFinal").get<word>("solver"), "PCG");
    EXPECT_EQ(d.subDict("Uexact").get<word>("solver"), "exact");  // literal before patterns
    EXPECT_TRUE(d.found("(U|p).*"));                              // literal text also matches
    EXPECT_FALSE(d.found("k"));
    EXPECT_EQ(d.toc()[0], "(U|p).*");
    EXPECT_EQ(d.toString().rfind("\"(U|p).*\"\n{\n", 0), 0u);
}


// * * * * * * * * * * * * * * * Duplicates * * * * * * * * * * * * * * * * //

TEST(Dictionary, duplicatesMergeByDefault)
{
    const dictionary d = parse(
        "merged { a 1; sub { x 1; y 2; } }\n"
        "other 5;\n"
        "merged { b 2; sub { y 20; z 30; } }\n"
        "p 1; q 0; p 2;\n"
        "dictThenPrim { a 1; } dictThenPrim 3;\n"
        "primThenDict 4; primThenDict { b 2; }\n");
    EXPECT_EQ(d.toc(), (std::vector<word>{"merged", "other", "p", "q", "dictThenPrim", "primThenDict"}));
    EXPECT_EQ(d.subDict("merged").toc(), (std::vector<word>{"a", "sub", "b"}));
    EXPECT_EQ(d.subDict("merged").subDict("sub").toc(), (std::vector<word>{"x", "y", "z"}));
    EXPECT_EQ(d.subDict("merged").subDict("sub").get<label>("y"), 20);
    EXPECT_EQ(d.get<label>("p"), 2);
    EXPECT_EQ(d.get<label>("dictThenPrim"), 3);
    EXPECT_EQ(d.subDict("primThenDict").get<label>("b"), 2);
    EXPECT_EQ(d.subDict("merged").subDict("sub").parent(), &d.subDict("merged"));
    EXPECT_EQ(d.subDict("merged").subDict("sub").name(), "case/system/testDict/merged/sub");
}

TEST(Dictionary, inputModes)
{
    ::testing::internal::CaptureStderr();
    const dictionary d = parse(
        "a 1;\nsub { x 1; y 2; }\n"
        "#inputMode overwrite\na 2;\nsub { z 3; }\n"
        "#inputMode protect\na 3;\nsub { w 4; }\nnewKey 5;\n"
        "#inputMode merge\nsub { x 10; }\n"
        "#inputMode default\n#default a 99;\n#default fresh 6;\n"
        "#overwrite sub { only 1; }\n#merge sub { more 2; }\n"
        "#inputMode warn\na 100;\nafter 1;\n");
    const std::string warnings = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(d.get<label>("a"), 2);
    EXPECT_EQ(d.subDict("sub").toc(), (std::vector<word>{"only", "more"}));
    EXPECT_EQ(d.get<label>("newKey"), 5);
    EXPECT_EQ(d.get<label>("fresh"), 6);
    EXPECT_EQ(d.get<label>("after"), 1);
    EXPECT_CONTAINS(warnings, "--> FOAM Warning :");
    EXPECT_CONTAINS(warnings, "Duplicate entry 'a'");
    EXPECT_CONTAINS(warnings, "at line 18");

    const FatalError err = fatalOf([] { parse("#inputMode error\na 1;\nb 2;\na 3;\n"); });
    EXPECT_EQ(err.message(), "duplicate entry: a");
    EXPECT_EQ(err.where().line, 4);
    const FatalError bad = fatalOf([] { parse("#inputMode sometimes\n"); });
    EXPECT_EQ(bad.message(), "Unknown #inputMode 'sometimes'");
    EXPECT_EQ(bad.validChoices().size(), 6u);
}

TEST(Dictionary, removeDirective)
{
    const dictionary d = parse(
        "a 1; b 2; c 3; alpha1 1; alpha2 2; beta 3;\n"
        "sub { x 1; y 2; #remove y }\n"
        "#remove a\n#remove (b c)\n#remove \"alpha.*\"\n#remove nothing\n"
        "later 1;\n#remove later\nlater 2;\n"
        "ab 1; ac 2; ad 3;\n#remove (\"a(b|c)\" ad)\n");
    EXPECT_EQ(d.toc(), (std::vector<word>{"beta", "sub", "later"}));
    EXPECT_EQ(d.subDict("sub").toc(), (std::vector<word>{"x"}));
    EXPECT_EQ(d.get<label>("later"), 2);
}


// * * * * * * * * * * * * * * * * Macros * * * * * * * * * * * * * * * * * //

TEST(Macros, scopingKinds)
{
    const dictionary d = parse(
        "a 1;\n"
        "ref { x 100; deep { y 200; } }\n"
        "name x;\n"
        "sub\n{\n"
        "    x 10;\n"
        "    y $a;\n"
        "    inner\n    {\n"
        "        w $x;\n"
        "        up $..x;\n"
        "        top $...a;\n"
        "        absolute $:ref.x;\n"
        "        braces ${:ref.deep.y};\n"
        "        slashUp ${../x};\n"
        "        slashTop ${/ref/deep/y};\n"
        "    }\n"
        "    afterInner $inner.w;\n"
        "}\n"
        "dotted $sub.x;\n"
        "dottedDeep $sub.inner.up;\n"
        "braced ${sub.x};\n"
        "nested ${sub.${name}};\n"
        "nestedDollar ${sub.$name};\n"
        "inList ($a (2 $a));\n"
        "counted 2($a 3);\n");
    const dictionary& inner = d.subDict("sub").subDict("inner");
    EXPECT_EQ(d.subDict("sub").get<label>("y"), 1);
    EXPECT_EQ(inner.get<label>("w"), 10);
    EXPECT_EQ(inner.get<label>("up"), 10);
    EXPECT_EQ(inner.get<label>("top"), 1);
    EXPECT_EQ(inner.get<label>("absolute"), 100);
    EXPECT_EQ(inner.get<label>("braces"), 200);
    EXPECT_EQ(inner.get<label>("slashUp"), 10);
    EXPECT_EQ(inner.get<label>("slashTop"), 200);
    EXPECT_EQ(d.subDict("sub").get<label>("afterInner"), 10);
    EXPECT_EQ(d.get<label>("dotted"), 10);
    EXPECT_EQ(d.get<label>("dottedDeep"), 10);
    EXPECT_EQ(d.get<label>("braced"), 10);
    EXPECT_EQ(d.get<label>("nested"), 10);
    EXPECT_EQ(d.get<label>("nestedDollar"), 10);
    EXPECT_EQ(writeTokensOf(d, "inList"), "( 1 ( 2 1 ) )");
    EXPECT_EQ(d.get<std::vector<label>>("counted"), (std::vector<label>{1, 3}));
}

TEST(Macros, lookupOrderAndShadowing)
{
    const dictionary d = parse(
        "b 1;\nsub { s1 $b; b 2; s2 $b; deeper { s3 $b; } }\nlater $b;\nb 3;\nlatest $b;\n");
    EXPECT_EQ(d.subDict("sub").get<label>("s1"), 1);
    EXPECT_EQ(d.subDict("sub").get<label>("s2"), 2);
    EXPECT_EQ(d.subDict("sub").subDict("deeper").get<label>("s3"), 2);
    EXPECT_EQ(d.get<label>("later"), 1);           // expanded when read
    EXPECT_EQ(d.get<label>("latest"), 3);
}

TEST(Macros, scopedMacrosAreNotSearchedUpwards)
{
    // as OpenFOAM: "$sub.x" from inside q looks for sub in q only
    const FatalError err = fatalOf([] { parse("sub { x 1; }\nq\n{\n    y $sub.x;\n}\n"); });
    EXPECT_EQ(err.message(), "Illegal dictionary entry or environment variable name \"sub.x\" "
                             "(undefined macro $sub.x)");
    EXPECT_EQ(err.where().line, 4);
    EXPECT_EQ(err.entry(), "q");
    // nor "$..x" beyond the level it names
    EXPECT_THROW(parse("a 1;\nouter { inner { p $..a; } }\n"), FatalError);
    const FatalError top = fatalOf([] { parse("a\n$..x;\n"); });
    EXPECT_EQ(top.message(), "No parent of current dictionary when searching for \".x\"");
    EXPECT_EQ(top.where().line, 2);
}

TEST(Macros, undefinedMacroNamesIt)
{
    const FatalError err = fatalOf([] { parse("a 1;\nb (1\n  $nothing);\n"); });
    EXPECT_CONTAINS(err.message(), "\"nothing\"");
    EXPECT_CONTAINS(err.message(), "$nothing");
    EXPECT_EQ(err.where().line, 3);
    EXPECT_EQ(err.where().file, "case/system/testDict");
}

TEST(Macros, environmentVariables)
{
    ScopedEnv var("SPH_DICT_TEST_VAR", "hello (1 2)");
    const dictionary d = parse("a $SPH_DICT_TEST_VAR;\nb ${SPH_DICT_TEST_VAR};\n");
    EXPECT_EQ(writeTokensOf(d, "a"), "hello ( 1 2 )");
    EXPECT_EQ(writeTokensOf(d, "b"), "hello ( 1 2 )");
    // the dictionary goes first
    EXPECT_EQ(parse("SPH_DICT_TEST_VAR 5;\nc $SPH_DICT_TEST_VAR;\n").get<label>("c"), 5);
}

TEST(Macros, wholeDictionaryMacros)
{
    const dictionary d = parse(
        "bar { x 1; y { z 2; } }\n"
        "foo $bar;\n"
        "fooMerged { w 0; }\nfooMerged $bar;\n"
        "copyThenOverride { $bar; x 3; y { w 4; } }\n"
        "overrideThenCopy { x 5; y { w 6; } $bar; }\n"
        "scoped { inner { $:bar.y; c 3; } sibling { s 1; } p { $..sibling; } }\n"
        "list ($bar.y $bar.y);\n");
    EXPECT_TRUE(d.isDict("foo"));
    EXPECT_TRUE(d.subDict("foo") == d.subDict("bar"));
    EXPECT_EQ(d.subDict("foo").subDict("y").parent(), &d.subDict("foo"));
    EXPECT_EQ(d.subDict("foo").subDict("y").scope(), "foo.y");
    EXPECT_EQ(d.subDict("fooMerged").toc(), (std::vector<word>{"w", "x", "y"}));
    EXPECT_EQ(d.subDict("copyThenOverride").get<label>("x"), 3);
    EXPECT_EQ(d.subDict("copyThenOverride").subDict("y").toc(), (std::vector<word>{"z", "w"}));
    EXPECT_EQ(d.subDict("overrideThenCopy").get<label>("x"), 1);   // as OpenFOAM: merged in order
    EXPECT_EQ(d.subDict("overrideThenCopy").subDict("y").toc(), (std::vector<word>{"w", "z"}));
    EXPECT_EQ(d.subDict("scoped").subDict("inner").toc(), (std::vector<word>{"z", "c"}));
    EXPECT_EQ(d.subDict("scoped").subDict("p").get<label>("s"), 1);
    EXPECT_EQ(writeTokensOf(d, "list"), "( { z 2 ; } { z 2 ; } )");
}

TEST(Macros, fvSolutionFinalIdiomUsesPatterns)
{
    const dictionary d = parse(
        "solvers\n{\n"
        "    \"(U|k)\" { solver PBiCG; relTol 0.1; }\n"
        "    \"(U|k)Final\" { $U; relTol 0; }\n"
        "}\n");
    const dictionary& final = d.subDict("solvers").subDict("UFinal");
    EXPECT_EQ(final.get<word>("solver"), "PBiCG");
    EXPECT_DOUBLE_EQ(final.get<scalar>("relTol"), 0);
    // a macro inside a primitive entry does not match patterns (as OpenFOAM)
    EXPECT_THROW(parse("\"(U|p).*\" 7;\nx $Ux;\n"), FatalError);
}

TEST(Macros, dictionaryMacroErrors)
{
    const FatalError undefined = fatalOf([] { parse("q\n{\n    $nothing;\n}\n"); });
    EXPECT_CONTAINS(undefined.message(), "Attempt to use undefined variable $nothing");
    EXPECT_EQ(undefined.where().line, 3);
    const FatalError primitive = fatalOf([] { parse("a 1;\nb { $a; }\n"); });
    EXPECT_CONTAINS(primitive.message(), "Attempt to use primitive entry 'a' as a sub-dictionary");
    EXPECT_EQ(primitive.where().line, 2);
}

TEST(Macros, findScoped)
{
    const dictionary d = parse(
        "a 1;\nalpha.water 0.5;\nsub { x 2; inner { y 3; } }\n\"p.*\" 4;\n");
    const dictionary& inner = d.subDict("sub").subDict("inner");
    EXPECT_EQ(d.findScoped("sub.inner.y")->tokens()[0].text, "3");
    EXPECT_EQ(d.findScoped("sub/inner/y")->tokens()[0].text, "3");
    EXPECT_EQ(inner.findScoped("..x")->tokens()[0].text, "2");
    EXPECT_EQ(inner.findScoped("../x")->tokens()[0].text, "2");
    EXPECT_EQ(inner.findScoped(":sub.x")->tokens()[0].text, "2");
    EXPECT_EQ(inner.findScoped("/a")->tokens()[0].text, "1");
    EXPECT_EQ(inner.findScoped("a")->tokens()[0].text, "1");            // recursive
    EXPECT_EQ(inner.findScoped("a", false), nullptr);
    EXPECT_EQ(d.findScoped("alpha.water")->tokens()[0].text, "0.5");     // a dotted keyword
    EXPECT_NE(d.findScoped("pp"), nullptr);
    EXPECT_EQ(d.findScoped("pp", true, false), nullptr);
    EXPECT_EQ(d.findScoped("sub.nothing"), nullptr);
    EXPECT_THROW(d.findScoped("..a"), FatalError);
}


// * * * * * * * * * * * * * * * * Includes * * * * * * * * * * * * * * * * //

TEST(Includes, corpusMain)
{
    const dictionary d = dictionary::read(corpus / "includes/main");
    EXPECT_EQ(d.get<label>("before"), 10);                      // overridden by an include
    EXPECT_EQ(d.get<label>("common"), 42);
    EXPECT_EQ(d.get<label>("leaf"), 42);                        // nested include, its macro
    EXPECT_EQ(d.get<label>("fromInclude"), 42);
    EXPECT_EQ(d.subDict("sub").get<label>("fromParent"), 1);
    EXPECT_EQ(d.subDict("sub").get<label>("fromUpwards"), 1);
    EXPECT_EQ(d.subDict("sub").get<label>("fromLocal"), 2);
    EXPECT_EQ(d.get<label>("fromHeaderFile"), 1);
    EXPECT_EQ(d.subDict("FoamFile").get<word>("object"), "includes");  // not the included header
    EXPECT_EQ(d.subDict("commonDict").toc(), (std::vector<word>{"k", "list", "extra"}));
    EXPECT_EQ(d.subDict("commonDict").get<word>("k"), "w");
    // entries remember the file they come from
    EXPECT_EQ(fs::path(d.location("common").file).filename(), "common");
    EXPECT_EQ(d.location("common").line, 2);
    EXPECT_EQ(d.location("after").file, (corpus / "includes/main").string());
}

TEST(Includes, caseRelativeAndEtc)
{
    TempDir tmp;
    tmp.write("etcStub/etc/caseDicts/fromEtc", "etcValue 3;\n");
    ScopedEnv project("WM_PROJECT_DIR", (tmp.path / "etcStub").string());
    tmp.write("case/constant/props", "rho 1000;\n");
    tmp.write("case/system/more", "mu 1e-3;\n");
    const fs::path file = tmp.write("case/system/dict",
        "#include \"$FOAM_CASE/constant/props\"\n"
        "#include \"<system>/more\"\n"
        "#include \"../constant/props\"\n"
        "name \"constant/props\";\n"
        "#include \"<case>/$name\"\n"
        "#includeEtc \"caseDicts/fromEtc\"\n"
        "#includeIfPresent \"$FOAM_CASE/none\"\n");
    const dictionary d = dictionary::read(file);
    EXPECT_EQ(d.get<label>("rho"), 1000);
    EXPECT_DOUBLE_EQ(d.get<scalar>("mu"), 1e-3);
    EXPECT_EQ(d.get<label>("etcValue"), 3);
    EXPECT_EQ(d.toc(), (std::vector<word>{"rho", "mu", "name", "etcValue"}));

    const FatalError etc = fatalOf([&] { parse("#includeEtc \"caseDicts/none\"\n"); });
    EXPECT_CONTAINS(etc.message(), "Cannot open etc file \"caseDicts/none\"");
}

TEST(Includes, missingIncludeNamesFileAndLine)
{
    TempDir tmp;
    const fs::path file = tmp.write("case/system/dict", "a 1;\nsub\n{\n    #include \"nothere\"\n}\n");
    const FatalError err = fatalOf([&] { dictionary::read(file); });
    EXPECT_EQ(err.message(), "Cannot open include file \"" + (tmp.path / "case/system/nothere").string()
              + "\" while reading dictionary \"" + file.string() + "/sub\"");
    EXPECT_EQ(err.where().file, file.string());
    EXPECT_EQ(err.where().line, 4);
    EXPECT_EQ(err.entry(), "sub");
}

TEST(Includes, errorInsideIncludedFileNamesThatFile)
{
    TempDir tmp;
    tmp.write("dir/frag", "x 1;\ny (1 2;\n");
    const fs::path file = tmp.write("dir/main", "#include \"frag\"\n");
    const FatalError err = fatalOf([&] { dictionary::read(file); });
    EXPECT_EQ(err.where().file, (tmp.path / "dir/frag").string());
    EXPECT_EQ(err.where().line, 2);
    EXPECT_CONTAINS(err.message(), "ill defined primitiveEntry starting at keyword 'y'");
}

TEST(Includes, missingFileAndIncludeLoop)
{
    const FatalError missing = fatalOf([] { dictionary::read("no/such/file"); });
    EXPECT_EQ(missing.message(), "Cannot open file \"no/such/file\"");
    TempDir tmp;
    const fs::path file = tmp.write("loop", "a 1;\n#include \"loop\"\n");
    EXPECT_CONTAINS(fatalOf([&] { dictionary::read(file); }).message(), "nested more than 64");
}

TEST(Includes, caseDirectory)
{
    EXPECT_EQ(caseDirectory("case/system/controlDict"), fs::path("case"));
    EXPECT_EQ(caseDirectory("case/constant/g"), fs::path("case"));
    EXPECT_EQ(caseDirectory("case/0.orig/U"), fs::path("case"));
    EXPECT_EQ(caseDirectory("case/constant/polyMesh/points"), fs::path("case"));
    EXPECT_EQ(caseDirectory("system/controlDict"), fs::path("."));
    {
        ScopedEnv env("FOAM_CASE", "/some/case");
        EXPECT_EQ(caseDirectory("elsewhere/dict"), fs::path("/some/case"));
        EXPECT_EQ(caseDirectory("case/system/controlDict"), fs::path("case"));
    }
}


// * * * * * * * * * * * * * * * Syntax errors * * * * * * * * * * * * * * * //

TEST(SyntaxErrors, unterminatedBraceNamesTheOpeningLine)
{
    const FatalError err = fatalOf([] { parse("a 1;\nsolvers\n{\n    p { solver PCG; }\n"); });
    EXPECT_TRUE(err.isIO());
    EXPECT_EQ(err.message(), "Unexpected EOF while reading dictionary entry 'solvers': "
                             "the '{' opened at line 3 is not closed");
    EXPECT_EQ(err.where().line, 3);
    EXPECT_EQ(err.where().file, "case/system/testDict");
}

TEST(SyntaxErrors, lineNumbersOfOtherErrors)
{
    struct Case { const char* text; const char* message; int line; };
    const Case cases[] = {
        {"a 1;\n}\n", "Unexpected '}' while reading dictionary", 2},
        {"a 1;\nb 2\n", "ill defined primitiveEntry starting at keyword 'b' on line 2", 2},
        {"a 1;\nsub\n{\n  b 1\n}\n", "Unexpected '}' at line 5 while reading entry 'b'", 4},
        {"a (1 2\n};\n", "Imbalanced brackets in entry 'a'", 2},
        {"a 1;\n\nb \"abc\ndef\";\n", "found '\\n' while reading string \"abc...\"", 3},
        {"a 1;\nb \"abc", "Unterminated string starting at line 2", 2},
        {"a 1;\n/* open\n", "Unterminated comment: '/*' opened at line 2", 2},
        {"x 1;\nb 1.2.3;\n", "Bad number '1.2.3'", 2},
        {"a\n'b';\n", "Invalid first character found : '", 2},
        {"a 1;\n2 3;\n", "Expected a keyword (a word or a quoted string), found label 2", 2},
        {"a 1;\n#frobnicate x\n", "Unknown or unsupported directive '#frobnicate'", 2},
        {"\n\"(U|p\" 1;\n", "Invalid regular expression in keyword \"(U|p\"", 2},
        {"a #{ code\n", "Unterminated verbatim string", 1},
        {"a\n${x;\n", "Unterminated macro '${x'", 2},
    };
    for (const Case& c : cases)
    {
        const FatalError err = fatalOf([&] { parse(c.text); });
        EXPECT_CONTAINS(err.message(), c.message);
        EXPECT_EQ(err.where().line, c.line) << c.text;
        EXPECT_EQ(err.where().file, "case/system/testDict") << c.text;
        EXPECT_TRUE(err.isIO()) << c.text;
    }
}


// * * * * * * * * * * * * * * * * Editing * * * * * * * * * * * * * * * * //

TEST(Dictionary, setSetDictRemove)
{
    dictionary d = parse("a 1;\nb { c 2; }\n");
    d.set("a", "(1 2 3)");
    d.set("z", "\"new value\"");
    EXPECT_EQ(d.get<std::vector<label>>("a"), (std::vector<label>{1, 2, 3}));
    EXPECT_EQ(d.get<word>("z"), "new value");
    EXPECT_EQ(d.toc(), (std::vector<word>{"a", "b", "z"}));

    dictionary& added = d.subDictOrAdd("added");
    added.set("k", "5");
    EXPECT_EQ(d.subDict("added").get<label>("k"), 5);
    EXPECT_EQ(&d.subDictOrAdd("b"), &d.subDict("b"));
    EXPECT_EQ(d.subDict("added").parent(), &d);
    EXPECT_EQ(d.subDict("added").scope(), "added");
    EXPECT_THROW(d.subDictOrAdd("a"), FatalError);

    dictionary& replaced = d.setDict("b", parse("x 9;"));
    EXPECT_EQ(replaced.toc(), (std::vector<word>{"x"}));
    EXPECT_EQ(replaced.parent(), &d);
    EXPECT_EQ(d.toc(), (std::vector<word>{"a", "b", "z", "added"}));

    EXPECT_TRUE(d.remove("a"));
    EXPECT_FALSE(d.remove("a"));
    EXPECT_FALSE(d.found("a"));
}

TEST(Dictionary, copyAndMoveAreDeepAndReparented)
{
    dictionary original = parse("a { b { c 1; } }\n");
    dictionary copy(original);
    EXPECT_TRUE(copy == original);
    EXPECT_EQ(copy.subDict("a").parent(), &copy);
    EXPECT_EQ(copy.subDict("a").subDict("b").parent(), &copy.subDict("a"));
    copy.subDictOrAdd("a").set("new", "1");
    EXPECT_FALSE(original.subDict("a").found("new"));
    EXPECT_TRUE(copy != original);

    dictionary assigned;
    assigned = copy;
    EXPECT_TRUE(assigned == copy);
    EXPECT_EQ(assigned.subDict("a").parent(), &assigned);

    dictionary moved(std::move(copy));
    EXPECT_EQ(moved.subDict("a").parent(), &moved);
    dictionary moveAssigned;
    moveAssigned = std::move(moved);
    EXPECT_EQ(moveAssigned.subDict("a").subDict("b").get<label>("c"), 1);
    EXPECT_EQ(moveAssigned.subDict("a").parent(), &moveAssigned);
}

TEST(Dictionary, equalityDetectsDifferences)
{
    const dictionary a = parse("x 1; s { y (1 2); }");
    EXPECT_TRUE(a == parse("x 1;\ns\n{\n    y ( 1 2 );\n}\n"));
    EXPECT_TRUE(a != parse("x 1.0; s { y (1 2); }"));     // token text differs
    EXPECT_TRUE(a != parse("x 1; s { y (1 2 3); }"));
    EXPECT_TRUE(a != parse("s { y (1 2); } x 1;"));
    EXPECT_TRUE(a != parse("x 1; \"s\" { y (1 2); }"));
    EXPECT_TRUE(a != parse("x 1; s (y (1 2));"));
    EXPECT_TRUE(a != parse("x \"1\"; s { y (1 2); }"));
}


// * * * * * * * * * * * * * * * * Round trip  * * * * * * * * * * * * * * * //

TEST(RoundTrip, trickyText)
{
    const dictionary d = parse(
        "FoamFile { version 2.0; object x; }\n"
        "s \"q \\\"x\\\" \\\\ end\";\nc \"line\\\ncontinued\";\n"
        "\"(U|p).*\" { a 1; }\nempty ;\nlist (1 (2 3) { k v; } \"s\");\n"
        "dims nu [m^2/s] 1e-6;\nv #{ code #};\nw div(phi,U);\nlongKeywordNameHere 1;\n");
    const dictionary again = parse(d.toString(true));
    EXPECT_TRUE(again == d) << d.toString(true) << "\n---\n" << again.toString(true);
    EXPECT_EQ(again.toString(true), d.toString(true));
    EXPECT_FALSE(parse(d.toString()).found("FoamFile"));
}

TEST(RoundTrip, everyCorpusFile)
{
    ScopedEnv var("SPH4FOAM_TEST_VAR", "hello (1 2)");
    ScopedEnv project("WM_PROJECT_DIR", "/usr/share/openfoam");
    int files = 0;
    for (const auto& item : fs::recursive_directory_iterator(corpus))
    {
        const fs::path rel = fs::relative(item.path(), corpus);
        const std::string top = rel.begin()->string();
        if (!item.is_regular_file() || top == "errors" || top == "expected") continue;
        if (rel.string().find("fragments") != std::string::npos) continue;
        if (rel == "case/system/caseDict" && !fs::exists("/usr/share/openfoam/etc")) continue;
        std::ifstream in(item.path());
        const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        if (!contains(text, "\nFoamFile\n{")) continue;       // fragments, README

        ::testing::internal::CaptureStderr();   // #inputMode warn
        const dictionary d = dictionary::read(item.path());
        ::testing::internal::GetCapturedStderr();
        const dictionary again = dictionary::parse(d.toString(true), item.path().string());
        EXPECT_TRUE(again == d) << rel;
        ++files;
    }
    EXPECT_GE(files, 10);
}

TEST(RoundTrip, expectedFilesAgreeWithKnownDifferences)
{
    // the corpus's documented differences from foamDictionary, checked here too
    ::testing::internal::CaptureStderr();
    for (const char* name : {"dictionaryCopy", "warnMode"})
    {
        const dictionary ours = dictionary::read(corpus / "knownDifferences" / name);
        const dictionary expected = dictionary::read(corpus / "expected/knownDifferences" / name);
        dictionary oursNoHeader = ours;
        dictionary expectedNoHeader = expected;
        oursNoHeader.remove("FoamFile");
        expectedNoHeader.remove("FoamFile");
        EXPECT_TRUE(oursNoHeader == expectedNoHeader) << name << ":\n" << ours.toString();
    }
    ::testing::internal::GetCapturedStderr();
}


// * * * * * * * * * * * * * Reliability (issue 11)  * * * * * * * * * * * * //

TEST(Dictionary, lookupsFollowEveryEdit)
{
    // the keyword index must follow appends, replacements, #remove and remove()
    dictionary d = parse("a 1;\n\"p.*\" 2;\nb 3;\na 4;\n#remove b\nc 5;\n\"q\" 6;\nq 7;\n");
    EXPECT_EQ(d.toc(), (std::vector<word>{"a", "p.*", "c", "q"}));
    EXPECT_EQ(d.get<label>("a"), 4);
    EXPECT_FALSE(d.found("b"));
    EXPECT_EQ(d.get<label>("c"), 5);
    EXPECT_EQ(d.get<label>("px"), 2);                   // pattern
    EXPECT_FALSE(d.findEntry("q")->isPattern());        // the literal q replaced "q"
    EXPECT_TRUE(d.remove("a"));
    d.set("a", "8");
    EXPECT_EQ(d.get<label>("a"), 8);
    EXPECT_EQ(d.get<label>("c"), 5);
    dictionary copy(d);
    copy.set("z", "9");
    EXPECT_EQ(copy.get<label>("z"), 9);
    EXPECT_FALSE(d.found("z"));
    dictionary moved(std::move(copy));
    EXPECT_EQ(moved.get<label>("c"), 5);
}

TEST(Dictionary, numbersOutOfRangeAreErrorsAtTheirEntry)
{
    for (const char* text : {"x 1e999;", "x -1e999;", "x (0 1e400 0);", "x 2e308;"})
    {
        const FatalError err = fatalOf([&] { parse("a 1;\n" + std::string(text) + "\n"); });
        EXPECT_CONTAINS(err.message(), "out of range");
        EXPECT_EQ(err.entry(), "x");
        EXPECT_EQ(err.where().line, 2);
    }
    const dictionary d = parse("f 1e39;\nn nan;\ntiny 1e-999;\n");
    EXPECT_CONTAINS(fatalOf([&] { d.get<float>("f"); }).message(), "out of range");
    EXPECT_CONTAINS(fatalOf([&] { d.get<scalar>("n"); }).message(), "expected scalar");
    EXPECT_EQ(d.get<scalar>("tiny"), 0);               // underflow is zero, as strtod
}

TEST(Dictionary, nestingIsBounded)
{
    auto nested = [](int n, const std::string& open, const std::string& close,
                     const std::string& inner)
    {
        std::string s;
        for (int i = 0; i < n; ++i) s += "k" + std::to_string(i) + " " + open;
        s += inner;
        for (int i = 0; i < n; ++i) s += close;
        return s;
    };
    EXPECT_NO_THROW(parse(nested(128, "{ ", " }", "x 1;")));
    EXPECT_CONTAINS(fatalOf([&] { parse(nested(129, "{ ", " }", "x 1;")); }).message(),
                    "nested more than 128 levels");
    EXPECT_CONTAINS(fatalOf([&] { parse("a " + std::string(200, '(') + "1"
                                        + std::string(200, ')') + ";"); }).message(),
                    "nested more than 128 levels");
    std::string copies = "d0 { x 1; }\n";
    for (int i = 1; i < 200; ++i)
    {
        copies += "d" + std::to_string(i) + " { y $d" + std::to_string(i - 1) + "; }\n";
    }
    EXPECT_CONTAINS(fatalOf([&] { parse(copies); }).message(), "Dictionary copied by $d");
}

TEST(Dictionary, corruptTextIsAnError)
{
    EXPECT_CONTAINS(fatalOf([&] { parse(std::string("a 1;\nb 2\0;", 10)); }).message(),
                    "NUL byte (0x00) at line 2");
    EXPECT_CONTAINS(fatalOf([&] { parse("a \"x\xc3(\";"); }).message(), "Invalid UTF-8 byte 0xc3");
    EXPECT_EQ(parse("// \xb0 latin-1 in a comment\na \"\xc2\xb0" "C\";").get<word>("a"), "\xc2\xb0" "C");
}
