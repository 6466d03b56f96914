// Dimensional analysis of a model (flightid/core/model_definition.h, as read
// from a model file): with the units declared for the states, inputs,
// parameters, constants, tables and outputs, every definition, state equation
// and output equation is checked, and each fault is reported at its place with
// the term as written, the unit found and the unit needed:
//   m.yaml:14:22: Lp*p has unit kg*rad/s, the equation needs rad/s^2
// The expressions are read by the one expression parser
// (flightid/core/expression_parser.h) with a backend that infers units
// instead of emitting instructions.
//
// The rules:
//   - Units compare by dimension, the exponents of kg, m, s and K. Angles are
//     dimensionless (the SI/BIPM convention: rad = m/m = 1), and so is "-":
//     Lp in 1/s times p in rad/s gives 1/s^2, which is rad/s^2; CLa in 1/rad
//     times alpha in rad is "-"; deg conforms to rad (reading the file
//     converted the numbers). Messages print the rad the declared units carry
//     (rad/s^2 rather than 1/s^2), all in SI units.
//   - x_dot = e: e has the unit of x per second. An output's equation has the
//     output's declared unit (a plain `alpha: deg` is the state alpha).
//   - A definition takes the unit inferred from its expression (model files
//     declare none for definitions).
//   - A number literal is dimensionless: 1 + Zq needs Zq dimensionless, while
//     2*V only scales V. The literal 0 conforms to every unit (x_dot = 0,
//     max(0, x)).
//   - + - min max and the arguments of atan2: one dimension. * and / add and
//     subtract the exponents. abs keeps the unit.
//   - sin cos tan (an angle), exp log: a dimensionless argument, a
//     dimensionless result; asin acos atan atan2 give rad.
//   - sqrt halves the exponents: its argument needs even ones (sqrt of
//     m^2/s^2 is m/s; sqrt of m is a fault).
//   - x^e: e is dimensionless. A constant e (a literal, a named constant, or an
//     expression of them, folded as the compiler folds it) multiplies the
//     exponents of x, which must stay whole numbers (V^2 is m^2/s^2, x^0.5 is
//     sqrt(x), V^1.5 of m/s is a fault). An e that is not constant (it depends
//     on a parameter, state or input) needs a dimensionless x, and the result
//     is dimensionless: no declared unit of a coefficient of V^lamT would hold
//     for every value lamT takes, so write (V/V_ref)^lamT with a constant
//     V_ref.
//   - A table's arguments have the dimension of its breakpoint units, its
//     result the unit of its values ("-" where breakpoint_unit or unit is not
//     written, as for any quantity declared without a unit).
//   - A division by a constant zero is a fault at the denominator: 1/0, x/c
//     with a named constant c = 0, x/(1 - 1) or any denominator that folds to
//     0, and 0 raised to a negative constant power.
// Where a sum mixes units, the terms that do not give what their place needs
// are reported, through the factors and divisors of known unit around the sum:
// in beta_dot = (Yb*beta + Yp*p)/V, Yp in kg reads "Yp*p has unit kg*rad/s,
// the equation needs m*rad/s^2 there". A sum whose place needs no particular
// unit (a definition, the base of a power) is judged by the unit most of its
// terms have (the first of equals).
//
// Not wired into reading or compiling: callers (the command line, fits) call
// CheckModelUnits or RequireConsistentUnits after io::ReadModelFile, next to
// CompiledModel, which does not check units.
#pragma once

#include <string>
#include <vector>

#include "flightid/core/model_definition.h"

namespace flightid {

struct UnitProblem {
  SourceLocation where;  // file, line and column of the term
  std::string term;      // the term as written, e.g. "Lp*p"
  std::string found;     // its unit, e.g. "kg*rad/s" ("" for a zero divisor)
  std::string needed;    // what its place needs, e.g. "rad/s^2" ("" likewise)
  std::string message;   // "Lp*p has unit kg*rad/s, the equation needs rad/s^2"
  // "file:line:column: message".
  std::string ToString() const;
};

// Every unit problem of `model`, ordered by file, line and column; empty when
// the model is consistent. What CompiledModel refuses in expressions (syntax,
// unknown names, circular definitions) throws InputError here too; other
// structural faults (duplicate names, missing equations) are left to it.
std::vector<UnitProblem> CheckModelUnits(const ModelDefinition& model);

// Throws the first problem of CheckModelUnits as an InputError at its file,
// line and column (saying how many more there are); returns when there is none.
void RequireConsistentUnits(const ModelDefinition& model);

}  // namespace flightid
