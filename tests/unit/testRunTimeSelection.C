// runTimeSelection.H: a keyword table selects from a dictionary entry, an unknown
// keyword is the IO error naming the entry and every keyword, and a type family's
// registrars build what New selects
#include "runTimeSelection.H"

#include <gtest/gtest.h>

using namespace sph;

namespace
{

enum class colour { red, green };

struct shape
{
    virtual ~shape() = default;
    virtual int corners() const = 0;
};
struct triangle : shape
{
    explicit triangle(int scale) : n_(3*scale) {}
    int corners() const override { return n_; }
    int n_;
};
using shapeTable = runTimeSelection<shape, int>;
const shapeTable::add<triangle> addTriangle("triangle");
struct square : shape { int corners() const override { return 4; } };
const shapeTable::add<> addSquare("square", [](int) -> std::unique_ptr<shape> { return std::make_unique<square>(); });

const selectionTable<colour> colours{{"red", colour::red}, {"green", colour::green}};

} // namespace

TEST(RunTimeSelection, selectsKeywordOrDefault)
{
    const dictionary d = dictionary::parse("paint green;", "case/system/testDict");
    EXPECT_EQ(colours.select(d, "paint"), colour::green);
    EXPECT_EQ(colours.select(d, "other", "red"), colour::red);
    EXPECT_EQ(colours.names(), (std::vector<word>{"red", "green"}));
}

TEST(RunTimeSelection, unknownKeywordListsEveryChoice)
{
    const dictionary d = dictionary::parse("\npaint blue;", "case/system/testDict");
    try
    {
        colours.select(d, "paint");
        FAIL() << "no error for an unknown keyword";
    }
    catch (const FatalError& e)
    {
        EXPECT_TRUE(e.isIO());
        EXPECT_EQ(e.message(), "Unknown paint 'blue'");
        EXPECT_EQ(e.where().line, 2);
        EXPECT_EQ(e.validChoices(), (std::vector<std::string>{"red", "green"}));
    }
}

TEST(RunTimeSelection, registeredTypesAreBuilt)
{
    const dictionary d = dictionary::parse("type triangle; other square; bad circle;", "case/system/testDict");
    EXPECT_EQ(shapeTable::New(d, "type", 2)->corners(), 6);
    EXPECT_EQ(shapeTable::New(d, "other", 2)->corners(), 4);
    EXPECT_THROW(shapeTable::New(d, "bad", 1), FatalError);
}
