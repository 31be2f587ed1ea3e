/*---------------------------------------------------------------------------*\
  sph4foam: selection by keyword, OpenFOAM's run-time selection tables in a
  few lines.

Description
    selectionTable<Value>: a table keyword -> value (an enum, a switch, a
    description, a factory) read from a dictionary entry. An unknown keyword is
    the FOAM FATAL IO ERROR of dictionary::getWord: file, line, entry and every
    valid choice, so the error lists exactly what the table holds.

    runTimeSelection<Base, Args...>: the table of a base class's types. Each type
    adds itself beside its class with one static registrar line, so adding a
    type adds a file (or a line), not a branch in an if-ladder (OpenFOAM's
    addToRunTimeSelectionTable). The table is a function-local static, built
    before its first use whatever the order of static initialisation.

Usage
    // a model option: keyword -> value
    const selectionTable<densityMode> modes{{"summation", densityMode::summation},
                                            {"continuity", densityMode::continuity}};
    const densityMode m = modes.select(dict, "density", "summation");   // default if absent

    // a family of types, constructed from (const dictionary&, int)
    using geometryTable = runTimeSelection<geometry, const dictionary&, int>;
    static const geometryTable::add<boxGeom> addBox("box");             // beside boxGeom
    static const geometryTable::add<> addCyl("cylinder", [](const dictionary& d, int)
        -> std::unique_ptr<geometry> { return std::make_unique<annulusGeom>(d, false); });
    std::unique_ptr<geometry> g = geometryTable::New(dict, "type", dict, dim);
\*---------------------------------------------------------------------------*/
#pragma once

#include "dictionary.H"
#include "error.H"

#include <initializer_list>
#include <memory>
#include <utility>
#include <vector>

namespace sph
{

template<class Value>
class selectionTable
{
public:
    selectionTable() = default;
    selectionTable(std::initializer_list<std::pair<word, Value>> entries) : entries_(entries) {}

    //- Add a keyword, or give an existing one a new value
    void add(const word& keyword, Value v)
    {
        for (auto& e : entries_) if (e.first == keyword) { e.second = std::move(v); return; }
        entries_.emplace_back(keyword, std::move(v));
    }

    const Value* find(const word& keyword) const
    {
        for (const auto& e : entries_) if (e.first == keyword) return &e.second;
        return nullptr;
    }

    //- The keywords, in the order added (errors print them sorted)
    std::vector<word> names() const
    {
        std::vector<word> n;
        for (const auto& e : entries_) n.push_back(e.first);
        return n;
    }

    const std::vector<std::pair<word, Value>>& entries() const { return entries_; }

    //- The value of a keyword the code itself names (not one read from a case)
    const Value& at(const word& keyword) const
    {
        if (const Value* v = find(keyword)) return *v;
        fatalError("'" + keyword + "' is not in the selection table", "selectionTable");
    }

    //- The value of d's entry key; fatal IO error listing every keyword if unknown
    const Value& select(const dictionary& d, const word& key) const
    {
        return at(d.getWord(key, names()));
    }

    //- As select, with deflt's value when d has no entry key
    const Value& select(const dictionary& d, const word& key, const word& deflt) const
    {
        return at(d.getWord(key, names(), deflt));
    }

private:
    std::vector<std::pair<word, Value>> entries_;
};


template<class Base, class... Args>
class runTimeSelection
{
public:
    using factory = std::unique_ptr<Base> (*)(Args...);

    static selectionTable<factory>& table()
    {
        static selectionTable<factory> t;
        return t;
    }

    //- Registrar: add<Type>("name") constructs Type(Args...); add<>("name", f) calls f
    template<class Type = void>
    struct add
    {
        explicit add(const word& name)
        {
            table().add(name, [](Args... a) -> std::unique_ptr<Base> { return std::make_unique<Type>(a...); });
        }
        add(const word& name, factory f) { table().add(name, f); }
    };

    //- The object of the type d's entry key names, from args
    static std::unique_ptr<Base> New(const dictionary& d, const word& key, Args... args)
    {
        return table().select(d, key)(args...);
    }
};

} // namespace sph
