/*---------------------------------------------------------------------------*\
  sph4foam: a scalar function of time read from a dictionary entry, in the
  style of OpenFOAM's Function1 (the ramp and the pressure of open boundaries).

Description
    f(t) for one of
        constant        f = c
        linearRamp      f = 0 for t < t0, (t - t0)/T up to t0 + T, then 1
        halfCosineRamp  f = 0 for t < t0, 0.5 (1 - cos(pi (t - t0)/T)), then 1
        table           linear interpolation of (t f) pairs, clamped at the ends
    A value object (no virtuals): copy it, call value(t).

Usage (one entry, here 'ramp'; any of the forms below)
    ramp        1;                                   // a plain number: constant
    ramp        constant 2.5;
    ramp        linearRamp { start 0; duration 0.01; };    // note the ';'
    ramp        { type halfCosineRamp; start 0; duration 0.01; }
    ramp        linearRamp;  rampCoeffs { start 0; duration 0.01; }
    ramp        table ((0 0) (0.01 1) (0.02 1));
    ramp        { type table; values ((0 0) (0.01 1)); }
    ramp        { type constant; value 2.5; }

    The inline form "key type { ... };" is one primitive entry (the tokens of
    the word and the braces), so it needs the closing ';' as every primitive
    entry (OpenFOAM reads it the same way); without it the next entry is
    swallowed and read() reports the tokens left over. The dictionary form
    "key { type ...; ... }" needs none.

    | keyword  | description                              | required | default |
    | type     | constant linearRamp halfCosineRamp table | yes      |         |
    | value    | c (constant, dictionary form)            | yes      |         |
    | start    | t0 (ramps)                               | no       | 0       |
    | duration | T > 0 (ramps)                            | yes      |         |
    | values   | ((t f) ...), t increasing (table)        | yes      |         |
\*---------------------------------------------------------------------------*/
#pragma once

#include "dictionary.H"

#include <utility>
#include <vector>

namespace sph
{

class function1
{
public:
    enum class kind { constant, linearRamp, halfCosineRamp, table };

    //- f = c
    explicit function1(scalar c = 0) : value_(c) {}

    //- Read entry 'key' of d (any form above); deflt (a constant) if absent.
    //  Fatal (IO) on an unknown type, naming the valid ones.
    static function1 read(const dictionary& d, const word& key, scalar deflt);

    scalar value(scalar t) const;

    kind type() const { return kind_; }

private:
    kind kind_ = kind::constant;
    scalar value_ = 0, start_ = 0, duration_ = 1;
    std::vector<std::pair<scalar, scalar>> table_;
};

} // namespace sph
